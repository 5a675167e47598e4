# HTML reports (inline SVG plots), progress of long runs.
bridgenav_library(NAME bridgenav_report DIR report
  DEPS bridgenav_core bridgenav_evaluation bridgenav_identification bridgenav_filters)
