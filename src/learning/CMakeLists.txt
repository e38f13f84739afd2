# Learning the cost (Section 5): expert-ordered groups, the ranking SVM (dlib), the boosted tree
# ranker (XGBoost) and pairwise accuracy, the synthetic expert (one function per rule) and the
# training groups it orders; the label page for a human expert in label/ (its own target: it
# needs a web server).
# XGBoost 1.7 (Debian libxgboost-dev) by its pkg-config module: the CMake package Debian ships
# names a program (xgboost::runxgboost) the package does not install, so find_package fails.
find_package(PkgConfig REQUIRED)
pkg_check_modules(XGBOOST REQUIRED IMPORTED_TARGET xgboost>=1.7)
foothold_add_library(learning
  SOURCES
    label_group.cc
    pairwise_accuracy.cc
    ranking_svm.cc
    boosted_ranker.cc
    cost_learning.cc
    training_groups.cc
    synthetic_expert.cc
    expert_labeling.cc
    expert_study.cc
  DEPS foothold::planning foothold::terrain
  PRIVATE_DEPS dlib::dlib PkgConfig::XGBOOST)
foothold_add_test(learning_test
  SOURCES
    test/label_group_test.cc
    test/pairwise_accuracy_test.cc
    test/ranking_svm_test.cc
    test/boosted_ranker_test.cc
    test/cost_learning_test.cc
    test/synthetic_expert_test.cc
    test/training_groups_test.cc
    test/expert_study_test.cc
  DEPS foothold::learning foothold::terrain nlohmann_json::nlohmann_json PkgConfig::XGBOOST)
if(FOOTHOLD_WITH_LABEL)
  add_subdirectory(label)
endif()
