# Ceres factors of the smoother (SPEC section 5). Only factors/ and estimation/
# include Ceres.
bridgenav_library(NAME bridgenav_factors DIR factors DEPS bridgenav_core Ceres::ceres)
