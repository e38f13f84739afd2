# The synthetic expert of Section 5.1 and the training groups it orders. It sits inside learn/ but
# needs select/ (candidate rectangles, body height), so it is its own target.
foothold_add_library(expert
  SOURCES training_groups.cc synthetic_expert.cc expert_labeling.cc expert_study.cc
  DEPS foothold::learn foothold::select foothold::features foothold::robot foothold::map
       foothold::terrain)
foothold_add_test(expert_test
  SOURCES test/synthetic_expert_test.cc test/training_groups_test.cc test/expert_study_test.cc
          test/expert_cli_test.cc
  DEPS foothold::expert foothold::terrain foothold::map nlohmann_json::nlohmann_json)
