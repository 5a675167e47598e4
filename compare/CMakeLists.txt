bridgenav_library(NAME bridgenav_compare DIR compare
  DEPS bridgenav_sim bridgenav_identification bridgenav_filters bridgenav_evaluation
       bridgenav_estimation)
