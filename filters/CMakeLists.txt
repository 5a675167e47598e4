# Online filters. fuzzylite (Mamdani inference from FLL rule files) serves the
# FIS noise adaptation; it stays private to this target's sources.
bridgenav_library(NAME bridgenav_filters DIR filters DEPS bridgenav_core PkgConfig::FUZZYLITE)
