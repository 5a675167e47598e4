bridgenav_library(NAME bridgenav_filters DIR filters DEPS bridgenav_core PkgConfig::FUZZYLITE)
