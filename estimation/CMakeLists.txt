# The smoother (SPEC section 5): window building, solving, the outage
# smoother around the online filter and the offline whole-drive refinement.
bridgenav_library(NAME bridgenav_estimation DIR estimation
                  DEPS bridgenav_factors bridgenav_filters bridgenav_core Ceres::ceres)
