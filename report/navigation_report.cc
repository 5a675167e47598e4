// Navigation sections of the HTML report (navigation_report.h).
#include "report/navigation_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "core/geodesy.h"
#include "core/io/text_util.h"
#include "core/units.h"
#include "evaluation/metrics.h"
#include "filters/chi_square.h"
#include "report/csv_table.h"

namespace bridgenav::report {
namespace {

constexpr double kHalfWidthPanel = 500;

std::string Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

std::vector<std::pair<double, double>> RelativeSpans(const std::vector<TimeWindow>& outages,
                                                     double t0) {
  std::vector<std::pair<double, double>> spans;
  for (const TimeWindow& w : outages) spans.push_back({w.start - t0, w.end - t0});
  return spans;
}

void ShadeOutages(const std::vector<TimeWindow>& outages, double t0, Plot* plot) {
  if (!outages.empty()) {
    plot->AddXSpans(RelativeSpans(outages, t0), kOrange, 0.18, "GNSS outage");
  }
}

std::string OutageName(const std::vector<TimeWindow>& outages, size_t k) {
  return "#" + std::to_string(k + 1) + " (" + Fixed(outages[k].duration(), 0) + " s)";
}

// East/north of a trajectory in the map frame, optionally limited to
// [t_lo, t_hi].
struct Track {
  std::vector<double> t, e, n;
};
Track ToTrack(const Trajectory& traj, const LocalEnu& enu, double t_lo = -INFINITY,
              double t_hi = INFINITY) {
  Track tr;
  for (const TrajectoryPoint& p : traj) {
    if (p.state.t < t_lo || p.state.t > t_hi) continue;
    const Eigen::Vector3d x = enu.ToEnu(p.state.lla);
    tr.t.push_back(p.state.t);
    tr.e.push_back(x.x());
    tr.n.push_back(x.y());
  }
  return tr;
}

Track GnssTrack(const GnssData& gnss, const LocalEnu& enu, double t_lo = -INFINITY,
                double t_hi = INFINITY) {
  Track tr;
  for (const GnssSample& s : gnss.samples) {
    if (s.t < t_lo || s.t > t_hi) continue;
    const Eigen::Vector3d x = enu.ToEnu(s.lla);
    tr.t.push_back(s.t);
    tr.e.push_back(x.x());
    tr.n.push_back(x.y());
  }
  return tr;
}

// The reference's points inside the outages (NaN between outages, so the
// line breaks).
Track OutageTrack(const Track& ref, const std::vector<TimeWindow>& outages) {
  Track out;
  for (const TimeWindow& w : outages) {
    for (size_t i = 0; i < ref.t.size(); ++i) {
      if (ref.t[i] >= w.start && ref.t[i] <= w.end) {
        out.t.push_back(ref.t[i]);
        out.e.push_back(ref.e[i]);
        out.n.push_back(ref.n[i]);
      }
    }
    out.t.push_back(kNaN);
    out.e.push_back(kNaN);
    out.n.push_back(kNaN);
  }
  return out;
}

struct Evaluated {
  evaluation::Alignment alignment;
  evaluation::EvaluationReport report;
};

Plot MapPlot(const std::string& title, int width, int height) {
  Plot p(title, width, height);
  p.set_equal_aspect(true);
  p.x().label = "east [m]";
  p.y().label = "north [m]";
  return p;
}

void AddMapContent(const NavigationReportInput& in, const LocalEnu& enu, double t_lo,
                   double t_hi, bool label_outages, Plot* p) {
  const Track ref = ToTrack(in.reference, enu, t_lo, t_hi);
  const Track gnss = GnssTrack(in.gnss, enu, t_lo, t_hi);
  if (!in.outages.empty()) {
    const Track o = OutageTrack(ref, in.outages);
    LineStyle s;
    s.color = kOrange;
    s.width_px = 7;
    s.opacity = 0.55;
    p->AddLine(o.e, o.n, s, "reference in GNSS outages");
  }
  if (!gnss.t.empty()) p->AddDots(gnss.e, gnss.n, kGrey, 2.2, "GNSS epochs", 0.9);
  LineStyle rs;
  rs.color = kBlack;
  rs.width_px = 1.6;
  p->AddLine(ref.e, ref.n, rs, in.reference_name);
  for (size_t k = 0; k < in.solutions.size(); ++k) {
    const Track t = ToTrack(in.solutions[k].trajectory, enu, t_lo, t_hi);
    LineStyle s;
    s.color = SeriesColor(static_cast<int>(k));
    s.width_px = 1.3;
    s.dash = k % 2 == 1 ? "5,2" : "";
    p->AddLine(t.e, t.n, s, in.solutions[k].name);
  }
  if (label_outages) {
    for (size_t k = 0; k < in.outages.size(); ++k) {
      // Label at the reference point nearest the outage start.
      for (size_t i = 0; i < ref.t.size(); ++i) {
        if (ref.t[i] >= in.outages[k].start) {
          p->AddText(ref.e[i], ref.n[i], "#" + std::to_string(k + 1), kVermillion);
          break;
        }
      }
    }
  }
}

void MapSections(const NavigationReportInput& in, const LocalEnu& enu, HtmlDocument* doc) {
  doc->Heading(2, "Map");
  Plot map = MapPlot("Trajectories (local ENU at the first reference epoch)", 1000, 640);
  AddMapContent(in, enu, -INFINITY, INFINITY, true, &map);
  doc->Figure(map, "Reference in black, solutions in colour, GNSS epochs as grey dots, the "
                   "reference inside each GNSS outage in orange (labels at the outage start).");
  if (in.outages.empty()) return;
  doc->Heading(3, "Each outage");
  std::vector<std::string> panels;
  const size_t n = std::min<size_t>(in.outages.size(), static_cast<size_t>(in.max_zoom_panels));
  for (size_t k = 0; k < n; ++k) {
    const TimeWindow& w = in.outages[k];
    const double pad = std::max(in.zoom_pad_min_s, in.zoom_pad_fraction * w.duration());
    Plot p = MapPlot("Outage " + OutageName(in.outages, k), kHalfWidthPanel, 380);
    AddMapContent(in, enu, w.start - pad, w.end + pad, false, &p);
    panels.push_back(doc->FigureHtml(p, "From " + Fixed(pad, 0) + " s before to " +
                                            Fixed(pad, 0) + " s after the outage."));
  }
  doc->Row(panels);
  if (n < in.outages.size()) {
    doc->Paragraph(std::to_string(in.outages.size() - n) + " more outages not shown.");
  }
}

std::vector<double> Times(const evaluation::Alignment& a, double t0) {
  std::vector<double> t;
  for (const evaluation::AlignedEpoch& e : a.epochs) t.push_back(e.t - t0);
  return t;
}

template <typename F>
std::vector<double> Map(const evaluation::Alignment& a, F f) {
  std::vector<double> v;
  for (const evaluation::AlignedEpoch& e : a.epochs) v.push_back(f(e));
  return v;
}

void ErrorSections(const NavigationReportInput& in, const std::vector<Evaluated>& ev, double t0,
                   HtmlDocument* doc) {
  doc->Heading(2, "Horizontal error");
  for (size_t k = 0; k < ev.size(); ++k) {
    const evaluation::Alignment& a = ev[k].alignment;
    Plot p("Horizontal error: " + in.solutions[k].name, 1000, 300);
    p.x().label = "time since the first reference epoch [s]";
    p.y().label = "horizontal error [m]";
    p.y().include_zero = true;
    ShadeOutages(in.outages, t0, &p);
    const std::vector<double> t = Times(a, t0);
    // The axis is set by the error; a band far above it (a long outage's
    // covariance) is clipped at the top instead of flattening the error.
    double max_error = 0.0;
    for (const evaluation::AlignedEpoch& e : a.epochs) {
      if (std::isfinite(e.horizontal_error())) max_error = std::max(max_error, e.horizontal_error());
    }
    if (max_error > 0.0) p.y().max = NiceTicks(0.0, 1.25 * max_error).back();
    const std::vector<double> zero(t.size(), 0.0);
    const std::vector<double> band = Map(a, [](const evaluation::AlignedEpoch& e) {
      return 3.0 * std::hypot(e.pos_std.x(), e.pos_std.y());
    });
    p.AddBand(t, zero, band, SeriesColor(static_cast<int>(k)), 0.2,
              "3-sigma (3 sqrt(std_e^2 + std_n^2))");
    LineStyle s;
    s.color = SeriesColor(static_cast<int>(k));
    p.AddLine(t, Map(a, [](const evaluation::AlignedEpoch& e) { return e.horizontal_error(); }),
              s, "horizontal error");
    doc->Figure(p, "The y axis reaches 1.25 x the largest error; the 3-sigma band is clipped "
                   "above it.");
  }

  doc->Heading(2, "Per-outage errors");
  if (in.outages.empty()) {
    doc->Paragraph("No GNSS outage (give --gnss or --outages).");
  } else {
    std::vector<std::string> cats;
    for (size_t o = 0; o < in.outages.size(); ++o) cats.push_back(OutageName(in.outages, o));
    const evaluation::Metric metrics[3] = {evaluation::kRmseH, evaluation::kMaxH,
                                           evaluation::kEndH};
    const char* titles[3] = {"Horizontal RMSE per outage", "Maximum horizontal error per outage",
                             "Horizontal error at the outage end"};
    std::vector<std::string> charts;
    for (int m = 0; m < 3; ++m) {
      BarChart bars(titles[m], cats, 620, 280);
      bars.y().label = "[m]";
      for (size_t k = 0; k < ev.size(); ++k) {
        std::vector<double> v;
        for (const evaluation::WindowMetrics& w : ev[k].report.outages) v.push_back(w[metrics[m]]);
        bars.AddSeries(in.solutions[k].name, SeriesColor(static_cast<int>(k)), v);
      }
      charts.push_back(doc->FigureHtml(bars));
    }
    std::vector<std::vector<std::string>> table;
    std::vector<std::string> header = {"outage", "start [s]", "duration [s]"};
    for (const ReportSolution& s : in.solutions) {
      for (const char* c : {"RMSE", "max", "end"}) header.push_back(s.name + " " + c + " [m]");
    }
    table.push_back(header);
    for (size_t o = 0; o < in.outages.size(); ++o) {
      std::vector<std::string> row = {"#" + std::to_string(o + 1),
                                      Fixed(in.outages[o].start - t0, 1),
                                      Fixed(in.outages[o].duration(), 1)};
      for (const Evaluated& e : ev) {
        for (evaluation::Metric m : metrics) row.push_back(Fixed(e.report.outages[o][m], 2));
      }
      table.push_back(row);
    }
    std::vector<std::string> outside = {"outside", "", ""};
    for (const Evaluated& e : ev) {
      outside.push_back(Fixed(e.report.outside[evaluation::kRmseH], 2));
      outside.push_back(Fixed(e.report.outside[evaluation::kMaxH], 2));
      outside.push_back("");
    }
    table.push_back(outside);
    charts.insert(charts.begin() + 1, HtmlDocument::TableHtml(table));
    doc->Row(charts);
  }

  doc->Heading(2, "Heading, velocity and height errors");
  struct Quantity {
    const char* title;
    const char* unit;
    double (*f)(const evaluation::AlignedEpoch&);
  };
  const Quantity quantities[] = {
      {"Heading error", "heading error [deg]",
       [](const evaluation::AlignedEpoch& e) { return RadToDeg(e.att_error.z()); }},
      {"Horizontal velocity error", "|v_EN error| [m/s]",
       [](const evaluation::AlignedEpoch& e) { return e.vel_error.head<2>().norm(); }},
      {"Height error", "up error [m]",
       [](const evaluation::AlignedEpoch& e) { return e.pos_error.z(); }},
  };
  for (const Quantity& q : quantities) {
    Plot p(q.title, 1000, 280);
    p.x().label = "time since the first reference epoch [s]";
    p.y().label = q.unit;
    ShadeOutages(in.outages, t0, &p);
    for (size_t k = 0; k < ev.size(); ++k) {
      LineStyle s;
      s.color = SeriesColor(static_cast<int>(k));
      s.width_px = 1.2;
      p.AddLine(Times(ev[k].alignment, t0), Map(ev[k].alignment, q.f), s, in.solutions[k].name);
    }
    if (p.HasData()) {
      doc->Figure(p);
    } else {
      doc->Paragraph(std::string(q.title) + ": no solution carries this quantity.");
    }
  }

  doc->Heading(2, "Consistency: position NEES");
  const double lo = filters::ChiSquareQuantile(3, 0.025), hi = filters::ChiSquareQuantile(3, 0.975);
  Plot p("Position NEES (3 dof) per epoch", 1000, 300);
  p.x().label = "time since the first reference epoch [s]";
  p.y().label = "NEES";
  p.y().log = true;
  ShadeOutages(in.outages, t0, &p);
  std::vector<std::vector<std::string>> table = {
      {"solution", "mean NEES", "epochs with std", "share inside the 95% ellipse"}};
  for (size_t k = 0; k < ev.size(); ++k) {
    p.AddDots(Times(ev[k].alignment, t0), Map(ev[k].alignment, PositionNees),
              SeriesColor(static_cast<int>(k)), 1.3, in.solutions[k].name, 0.6);
    const evaluation::WindowMetrics& all = ev[k].report.all;
    table.push_back({in.solutions[k].name, Fixed(all[evaluation::kNeesPos], 2),
                     std::to_string(all.nees_epochs), Fixed(all[evaluation::kShareIn95], 3)});
  }
  LineStyle band;
  band.color = kBlack;
  band.dash = "6,3";
  p.AddHLine(lo, band, "chi-square(3) 2.5% / 97.5%: " + Fixed(lo, 3) + " / " + Fixed(hi, 2));
  p.AddHLine(hi, band, "");
  LineStyle mean;
  mean.color = kGrey;
  p.AddHLine(3.0, mean, "expected value 3");
  if (p.HasData()) {
    doc->Row({doc->FigureHtml(p, "A consistent filter keeps 95% of the epochs between the "
                                 "dashed lines."),
              HtmlDocument::TableHtml(table)});
  } else {
    doc->Paragraph("No solution carries position standard deviations: no NEES.");
  }
}

}  // namespace

double PositionNees(const evaluation::AlignedEpoch& e) {
  if (!e.pos_std.allFinite() || !(e.pos_std.array() > 0.0).all()) return kNaN;
  return e.pos_error.cwiseQuotient(e.pos_std).squaredNorm();
}

Status AppendNavigationSections(const NavigationReportInput& in, HtmlDocument* doc) {
  if (in.solutions.empty()) return Status::Error("no solution to report (--solution)");
  if (in.reference.size() < 2) {
    return Status::Error(in.reference_name + ": the reference needs at least 2 epochs");
  }
  const double t0 = in.reference.front().state.t;
  const LocalEnu enu(in.reference.front().state.lla);
  std::vector<Evaluated> ev;
  for (const ReportSolution& s : in.solutions) {
    Evaluated e;
    BRIDGENAV_ASSIGN_OR_RETURN(
        e.alignment, evaluation::AlignToReference(s.trajectory, in.reference, in.alignment)
                         .WithContext(s.name + " against " + in.reference_name));
    if (e.alignment.epochs.empty()) {
      return Status::Error(s.name + ": no epoch inside the reference's time span");
    }
    BRIDGENAV_ASSIGN_OR_RETURN(e.report, evaluation::Evaluate(e.alignment, in.outages));
    ev.push_back(std::move(e));
  }
  std::string summary = std::to_string(in.solutions.size()) + " solution(s) against " +
                        in.reference_name + " (" + std::to_string(in.reference.size()) +
                        " epochs, " + Fixed(in.reference.back().state.t - t0, 1) + " s), " +
                        std::to_string(in.outages.size()) + " GNSS outage(s)";
  if (!in.gnss.samples.empty()) {
    summary += ", " + std::to_string(in.gnss.samples.size()) + " GNSS epochs";
  }
  doc->Paragraph(summary + "; errors are solution minus reference in the reference's local "
                           "ENU frame, evaluated at " +
                 Fixed(in.alignment.eval_rate_hz, 1) + " Hz (as bridgenav evaluate).");
  MapSections(in, enu, doc);
  ErrorSections(in, ev, t0, doc);
  for (const ReportSolution& s : in.solutions) {
    if (s.debug_dir.empty()) continue;
    BRIDGENAV_RETURN_IF_ERROR(AppendDebugSections(s.name, s.debug_dir, t0, in.outages, doc));
  }
  return Status::Ok();
}

Status AppendDebugSections(const std::string& name, const std::string& debug_dir, double t0,
                           const std::vector<TimeWindow>& outages, HtmlDocument* doc) {
  namespace fs = std::filesystem;
  const std::string epochs_path = debug_dir + "/gnss_epochs.csv";
  const std::string windows_path = debug_dir + "/smoother_windows.csv";
  std::error_code ec;
  const bool has_epochs = fs::exists(epochs_path, ec);
  const bool has_windows = fs::exists(windows_path, ec);
  if (!has_epochs && !has_windows) {
    return Status::Error(debug_dir + ": neither gnss_epochs.csv nor smoother_windows.csv "
                                     "(the directory of `bridgenav run --debug_out`)");
  }
  doc->Heading(2, "Filter internals: " + name);
  auto time_plot = [&](const std::string& title, const std::string& ylabel) {
    Plot p(title, 1000, 280);
    p.x().label = "time since the first reference epoch [s]";
    p.y().label = ylabel;
    ShadeOutages(outages, t0, &p);
    return p;
  };
  if (has_epochs) {
    BRIDGENAV_ASSIGN_OR_RETURN(const CsvTable t, CsvTable::Read(epochs_path));
    BRIDGENAV_RETURN_IF_ERROR(t.Require({"t_s", "accepted", "nis", "gate", "eta"}));
    BRIDGENAV_ASSIGN_OR_RETURN(std::vector<double> time, t.Numbers("t_s"));
    for (double& v : time) v -= t0;
    BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<double> accepted, t.Numbers("accepted"));
    BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<double> nis, t.Numbers("nis"));
    BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<double> gate, t.Numbers("gate"));
    std::vector<double> ta, na, tr, nr;
    int64_t n_acc = 0, n_rej = 0;
    for (size_t i = 0; i < time.size(); ++i) {
      if (accepted[i] > 0.5) {
        ta.push_back(time[i]), na.push_back(nis[i]), ++n_acc;
      } else {
        tr.push_back(time[i]), nr.push_back(nis[i]), ++n_rej;
      }
    }
    Plot p = time_plot("NIS per GNSS epoch and the gate", "NIS");
    p.y().log = true;
    p.AddDots(ta, na, kBlue, 1.6, "accepted (" + std::to_string(n_acc) + ")");
    p.AddDots(tr, nr, kVermillion, 2.4, "rejected by the gate (" + std::to_string(n_rej) + ")");
    LineStyle g;
    g.color = kBlack;
    g.dash = "6,3";
    g.width_px = 1.0;
    p.AddLine(time, gate, g, "gate (chi-square quantile of the dimension)");
    doc->Figure(p, "Normalised innovation squared z^T S^-1 z of each GNSS epoch (" + epochs_path +
                       ").");
    // FIS scales.
    Plot f = time_plot("FIS scale factors", "scale");
    f.y().log = true;
    const char* axes[6] = {"e", "n", "u", "ve", "vn", "vu"};
    int c = 0;
    for (const char* a : axes) {
      const std::string col = std::string("mu_") + a;
      if (!t.Has(col)) continue;
      BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<double> mu, t.Numbers(col));
      LineStyle s;
      s.color = SeriesColor(c++);
      s.width_px = 1.1;
      f.AddLine(time, mu, s, "mu_" + std::string(a) + " (R scale)");
    }
    BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<double> eta, t.Numbers("eta"));
    LineStyle es;
    es.color = kBlack;
    es.width_px = 1.8;
    f.AddLine(time, eta, es, "eta (Q scale)");
    doc->Figure(f, "mu = 1 and eta = 1 throughout for solutions without the FIS.");
    // Bias estimates with 1-sigma (columns written by run --debug_out since
    // the report; older files have none).
    struct Bias {
      const char* prefix;
      const char* unit_suffix;
      const char* title;
      const char* unit;
      double scale;
    };
    const Bias biases[2] = {
        {"bg", "rad_per_s", "Gyro bias estimate (+- 1 sigma)", "[deg/h]", RadPerSToDegPerHour(1.0)},
        {"ba", "mps2", "Accelerometer bias estimate (+- 1 sigma)", "[mg]", 1e3 / kStandardGravity}};
    for (const Bias& b : biases) {
      Plot bp = time_plot(b.title, b.unit);
      bool any = false;
      int axis = 0;
      for (const char* xyz : {"x", "y", "z"}) {
        const std::string col = std::string(b.prefix) + "_" + xyz + "_" + b.unit_suffix;
        const std::string sd = "std_" + col;
        if (!t.Has(col) || !t.Has(sd)) continue;
        BRIDGENAV_ASSIGN_OR_RETURN(std::vector<double> v, t.Numbers(col));
        BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<double> s, t.Numbers(sd));
        std::vector<double> lo(v.size()), hi(v.size());
        for (size_t i = 0; i < v.size(); ++i) {
          v[i] *= b.scale;
          lo[i] = v[i] - b.scale * s[i];
          hi[i] = v[i] + b.scale * s[i];
        }
        bp.AddBand(time, lo, hi, SeriesColor(axis), 0.18, "");
        LineStyle ls;
        ls.color = SeriesColor(axis);
        bp.AddLine(time, v, ls, xyz);
        ++axis;
        any = true;
      }
      if (any) doc->Figure(bp, "Total bias (turn-on + 1GMP) after each GNSS epoch, body axes.");
    }
  }
  if (has_windows) {
    BRIDGENAV_ASSIGN_OR_RETURN(const CsvTable w, CsvTable::Read(windows_path));
    BRIDGENAV_RETURN_IF_ERROR(w.Require({"window", "t0_s", "t_end_s", "status"}));
    doc->Heading(3, "Smoother windows");
    const char* cols[] = {"window",      "t0_s",         "t_end_s",          "status",
                          "iterations",  "final_cost",   "solve_time_s",     "gnss_chi2_filter",
                          "gnss_chi2_smoother", "reason"};
    std::vector<std::vector<std::string>> table;
    std::vector<std::string> header;
    for (const char* c : cols) {
      if (w.Has(c)) header.push_back(c);
    }
    table.push_back(header);
    BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<double> w0, w.Numbers("t0_s"));
    BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<double> w1, w.Numbers("t_end_s"));
    for (size_t r = 0; r < w.rows(); ++r) {
      std::vector<std::string> row;
      for (const std::string& c : header) {
        if (c == "t0_s") {
          row.push_back(Fixed(w0[r] - t0, 1) + " (rel.)");
        } else if (c == "t_end_s") {
          row.push_back(Fixed(w1[r] - t0, 1) + " (rel.)");
        } else {
          row.push_back(w.Text(r, c));
        }
      }
      table.push_back(row);
    }
    std::vector<std::string> parts = {HtmlDocument::TableHtml(table)};
    // Refined / identified beta per axis and window.
    const char* ax[6] = {"gx", "gy", "gz", "ax", "ay", "az"};
    std::vector<std::string> cats;
    for (size_t r = 0; r < w.rows(); ++r) cats.push_back("window " + w.Text(r, "window"));
    BarChart bars("Smoother: refined / identified 1GMP beta", cats, 620, 280);
    bars.y().label = "beta / beta_identified";
    bool any = false;
    for (int a = 0; a < 6; ++a) {
      const std::string b = std::string("beta_") + ax[a], bid = std::string("beta_id_") + ax[a];
      if (!w.Has(b) || !w.Has(bid)) continue;
      BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<double> vb, w.Numbers(b));
      BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<double> vid, w.Numbers(bid));
      std::vector<double> ratio(vb.size());
      for (size_t i = 0; i < vb.size(); ++i) ratio[i] = vid[i] > 0 ? vb[i] / vid[i] : kNaN;
      bars.AddSeries(ax[a], SeriesColor(a), ratio);
      any = true;
    }
    if (any && w.rows() > 0) parts.push_back(doc->FigureHtml(bars));
    doc->Row(parts);
  }
  return Status::Ok();
}

}  // namespace bridgenav::report
