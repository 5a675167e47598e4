# Online filters. fuzzylite (Mamdani inference from FLL rule files) serves the
# FIS noise adaptation; it stays private to this target's sources.
bridgenav_library(NAME bridgenav_filters DIR filters DEPS bridgenav_core PkgConfig::FUZZYLITE)

# The default rule base is compiled in as well, so `--solution fs` works from
# any working directory; data/fis/fis_soekf.fll stays the one copy.
file(READ "${CMAKE_SOURCE_DIR}/data/fis/fis_soekf.fll" BRIDGENAV_FIS_RULES)
configure_file("${CMAKE_SOURCE_DIR}/filters/default_fis_rules.cc.in"
               "${CMAKE_BINARY_DIR}/generated/filters/default_fis_rules.cc" @ONLY)
target_sources(bridgenav_filters PRIVATE
               "${CMAKE_BINARY_DIR}/generated/filters/default_fis_rules.cc")
