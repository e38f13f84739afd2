// LabelSession: the groups offered are the sampler's, labels are written as docs/LEARNING.md says,
// bad orders write nothing, and a session resumes after the groups already in the file.
#include "foothold/learning/label/label_session.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "foothold/base/error.h"
#include "foothold/learning/label/group_view.h"
#include "foothold/planning/feature_vector.h"
#include "foothold/robot/kinematics.h"
#include "foothold_testing/label_test_map.h"

namespace foothold {
namespace {

using label_test::Slurp;
using label_test::TempPath;
using label_test::TestMap;
using label_test::WriteText;

LabelSessionOptions Options(const std::string& labels, std::uint64_t seed = 5) {
  LabelSessionOptions o;
  o.groups.seed = seed;
  o.map_path = "maps/test.map";
  o.labels_path = labels;
  o.expert_name = "tester";
  return o;
}

std::vector<TrainingGroup> SamplerGroups(int poses, std::uint64_t seed = 5) {
  TrainingGroupOptions o;
  o.seed = seed;
  o.groups_per_leg = poses;
  return GenerateTrainingGroups(RobotModel::Paper(), TestMap(), o).groups;
}

void ExpectSameGroup(const TrainingGroup& a, const TrainingGroup& b) {
  EXPECT_EQ(a.leg, b.leg);
  EXPECT_EQ(a.pose.p_W_center, b.pose.p_W_center);
  EXPECT_EQ(a.pose.heading_rad, b.pose.heading_rad);
  EXPECT_EQ(a.cells, b.cells);
  for (int k = 0; k < kGroupSize; ++k) {
    EXPECT_EQ(a.features[static_cast<std::size_t>(k)], b.features[static_cast<std::size_t>(k)]);
  }
}

TEST(LabelSession, OffersTheExpertSamplersGroupsInOrder) {
  const std::string out = TempPath("order.jsonl");
  std::remove(out.c_str());
  LabelSession session(RobotModel::Paper(), TestMap(), Options(out));
  const auto expected = SamplerGroups(3);
  ASSERT_EQ(expected.size(), 12u);
  for (int k = 0; k < 12; ++k) {
    ASSERT_EQ(session.current_id(), k);
    ExpectSameGroup(session.current(), expected[static_cast<std::size_t>(k)]);
    session.Skip(k);
  }
  EXPECT_EQ(session.summary().skipped, 12);
  // Skipping saves nothing, so no label file is created.
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(LabelSession, LegFilterKeepsTheSequenceIndices) {
  const std::string out = TempPath("leg.jsonl");
  std::remove(out.c_str());
  LabelSessionOptions o = Options(out);
  o.leg = Leg::kLB;
  LabelSession session(RobotModel::Paper(), TestMap(), o);
  const auto expected = SamplerGroups(3);
  for (int pose = 0; pose < 3; ++pose) {
    const int id = 4 * pose + LegIndex(Leg::kLB);
    ASSERT_EQ(session.current_id(), id);
    EXPECT_EQ(session.current().leg, Leg::kLB);
    ExpectSameGroup(session.current(), expected[static_cast<std::size_t>(id)]);
    session.Skip(id);
  }
}

TEST(LabelSession, SubmitAppendsTheDesignFormatLine) {
  const std::string out = TempPath("submit.jsonl");
  std::remove(out.c_str());
  LabelSession session(RobotModel::Paper(), TestMap(), Options(out, 9));
  const TrainingGroup group = session.current();
  const LabelGroup written = session.Submit(0, {2, 0, 3, 1});
  const auto labels = ReadLabelGroups(out);
  ASSERT_EQ(labels.size(), 1u);
  const LabelGroup& g = labels[0];
  EXPECT_EQ(g.leg, group.leg);
  EXPECT_EQ(g.order, (std::array<int, 4>{2, 0, 3, 1}));
  EXPECT_EQ(g.source.value_or(""), "human:tester");
  EXPECT_EQ(g.map_path.value_or(""), "maps/test.map");
  EXPECT_EQ(g.seed.value_or(0), 9u);
  ASSERT_TRUE(g.p_W_center && g.heading_deg && g.p_W_default && g.p_W_candidates);
  EXPECT_NEAR((*g.p_W_center - group.pose.p_W_center).norm(), 0.0, 1e-12);
  EXPECT_NEAR(*g.heading_deg, RadToDeg(group.pose.heading_rad), 1e-12);
  EXPECT_NEAR((*g.p_W_default - group.p_W_default).norm(), 0.0, 1e-12);
  for (int k = 0; k < kGroupSize; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const Eigen::Vector2d p = (*g.p_W_candidates)[uk];
    EXPECT_NEAR((p - group.p_W_candidates[uk]).norm(), 0.0, 1e-12);
    // The features are xi of Eq. 20 at the candidate, recomputed independently (PCA on demand).
    const auto cell = TestMap().geometry().CellAt(p);
    ASSERT_TRUE(cell.has_value());
    const auto xi =
        ComputeFeatureVector(TestMap(), *cell, *g.p_W_default, DegToRad(*g.heading_deg));
    ASSERT_TRUE(xi.has_value());
    for (int f = 0; f < kFeatureCount; ++f) {
      EXPECT_NEAR(g.features[uk][f], (*xi)[f], 1e-12) << "candidate " << k << " feature " << f;
    }
  }
  EXPECT_EQ(LabelGroupToJson(written).dump(), LabelGroupToJson(g).dump());
  EXPECT_EQ(session.current_id(), 1);
  EXPECT_EQ(session.summary().saved, 1);
  EXPECT_EQ(session.summary().saved_per_leg[group.leg], 1);
}

TEST(LabelSession, RejectsBadOrdersAndStaleIdsWritingNothing) {
  const std::string out = TempPath("bad.jsonl");
  std::remove(out.c_str());
  LabelSession session(RobotModel::Paper(), TestMap(), Options(out));
  session.Submit(0, {0, 1, 2, 3});
  const std::string before = Slurp(out);
  for (const std::vector<int>& bad : std::vector<std::vector<int>>{
           {0, 1, 2}, {0, 1, 2, 3, 0}, {0, 0, 1, 2}, {0, 1, 2, 4}, {-1, 0, 1, 2}, {}}) {
    try {
      session.Submit(1, bad);
      ADD_FAILURE() << "accepted a bad order";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("0, 1, 2, 3 once each"), std::string::npos) << e.what();
    }
  }
  try {
    session.Submit(0, {0, 1, 2, 3});  // already saved: no longer on offer
    ADD_FAILURE() << "accepted a stale group id";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("group_id 0 is not the group on offer (1)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(session.Skip(7), InputError);
  EXPECT_EQ(Slurp(out), before);
  EXPECT_EQ(session.current_id(), 1);
  EXPECT_EQ(session.summary().saved, 1);
  EXPECT_EQ(session.summary().skipped, 0);
}

TEST(LabelSession, StopsAtTheTargetAndAcceptsNothingAfter) {
  const std::string out = TempPath("target.jsonl");
  std::remove(out.c_str());
  LabelSessionOptions o = Options(out);
  o.target_groups = 2;
  LabelSession session(RobotModel::Paper(), TestMap(), o);
  session.Submit(0, {3, 2, 1, 0});
  EXPECT_FALSE(session.done());
  session.Skip(1);
  session.Submit(2, {0, 1, 2, 3});
  EXPECT_TRUE(session.done());
  EXPECT_EQ(session.summary().stop_reason, LabelStopReason::kTarget);
  EXPECT_THROW(session.Submit(3, {0, 1, 2, 3}), InputError);
  EXPECT_EQ(ReadLabelGroups(out).size(), 2u);
}

// Stopping a session that saved nothing leaves no empty label file (train would reject it); an
// existing file is kept.
TEST(LabelSession, SavingNothingLeavesNoNewFile) {
  const std::string out = TempPath("nothing_saved.jsonl");
  std::remove(out.c_str());
  {
    LabelSession session(RobotModel::Paper(), TestMap(), Options(out));
    EXPECT_FALSE(std::filesystem::exists(out));
    session.Skip(0);
    session.Stop();
    EXPECT_EQ(session.summary().saved, 0);
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  {
    LabelSession session(RobotModel::Paper(), TestMap(), Options(out));
    session.Submit(0, {1, 0, 2, 3});
    EXPECT_EQ(ReadLabelGroups(out).size(), 1u);  // the first saved group creates the file
  }
  const std::string before = Slurp(out);
  {
    LabelSession session(RobotModel::Paper(), TestMap(), Options(out));
    session.Finish();
  }
  EXPECT_EQ(Slurp(out), before);  // an existing file stays
}

TEST(LabelSession, ResumesAfterTheLastGroupOfTheFileKeepingItVerbatim) {
  const std::string out = TempPath("resume.jsonl");
  std::remove(out.c_str());
  {
    LabelSession first(RobotModel::Paper(), TestMap(), Options(out));
    first.Submit(0, {0, 1, 2, 3});
    first.Skip(1);
    first.Skip(2);
    first.Submit(3, {1, 0, 2, 3});
    first.Skip(4);  // skipped after the last saved group: offered again on resume
    first.Finish();
    EXPECT_EQ(first.summary().stop_reason, LabelStopReason::kFinish);
  }
  // A group from another tool with a key the label format does not know, without a trailing
  // newline: kept byte for byte.
  const std::string foreign =
      R"({"leg":"RB","order":[0,1,2,3],"features":[[0,0,0,0,0,0,0,0,0,0,0],)"
      R"([1,1,1,1,1,1,1,1,1,1,1],[2,2,2,2,2,2,2,2,2,2,2],[3,3,3,3,3,3,3,3,3,3,3]],"note":"x"})";
  const std::string first_text = Slurp(out);
  WriteText(out, first_text + foreign);

  {
    LabelSession second(RobotModel::Paper(), TestMap(), Options(out));
    EXPECT_EQ(second.summary().existing, 3);
    EXPECT_EQ(second.summary().existing_matched, 2);
    EXPECT_EQ(second.summary().resumed_at, 4);
    EXPECT_EQ(second.current_id(), 4);
    ExpectSameGroup(second.current(), SamplerGroups(2)[4]);
    second.Submit(4, {3, 1, 2, 0});
  }
  const std::string text = Slurp(out);
  EXPECT_EQ(text.substr(0, first_text.size() + foreign.size() + 1), first_text + foreign + "\n");
  const auto labels = ReadLabelGroups(out);
  ASSERT_EQ(labels.size(), 4u);
  EXPECT_EQ(labels[3].order, (std::array<int, 4>{3, 1, 2, 0}));
  EXPECT_TRUE(internal::LabelMatchesGroup(labels[3], SamplerGroups(2)[4]));

  // Another seed is another sequence: nothing of the file matches, labelling starts at 0.
  LabelSession other(RobotModel::Paper(), TestMap(), Options(out, 6));
  EXPECT_EQ(other.summary().existing, 4);
  EXPECT_EQ(other.summary().existing_matched, 0);
  EXPECT_EQ(other.current_id(), 0);
}

TEST(LabelSession, MalformedLabelFileIsRejectedAndLeftAlone) {
  const std::string out = TempPath("malformed.jsonl");
  const std::string text = "{\"leg\":\"LF\",\"order\":[0,1,2,3]}\n";  // no features
  WriteText(out, text);
  try {
    LabelSession session(RobotModel::Paper(), TestMap(), Options(out));
    ADD_FAILURE() << "accepted a malformed label file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(out), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("line 1"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Slurp(out), text);
}

TEST(LabelSession, ASecondSessionOnTheSameFileFailsAtOnce) {
  const std::string out = TempPath("locked.jsonl");
  std::remove(out.c_str());
  {
    LabelSession first(RobotModel::Paper(), TestMap(), Options(out));
    first.Submit(0, {0, 1, 2, 3});
    EXPECT_TRUE(std::filesystem::exists(out + ".lock"));
    try {
      LabelSession second(RobotModel::Paper(), TestMap(), Options(out, 9));
      ADD_FAILURE() << "two sessions on one label file";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "label file '" + out +
                                           "' is in use by another foothold label (it holds '" +
                                           out + ".lock'); stop that one or choose another -o");
    }
    first.Submit(1, {3, 2, 1, 0});  // the first one goes on, its labels intact
  }
  EXPECT_EQ(ReadLabelGroups(out).size(), 2u);
  EXPECT_FALSE(std::filesystem::exists(out + ".lock"));  // removed at release
  // A stale lock file (left by a killed process) does not block.
  WriteText(out + ".lock", "");
  LabelSession again(RobotModel::Paper(), TestMap(), Options(out));
  EXPECT_EQ(again.summary().existing, 2);
}

TEST(LabelSession, DeepOrLongLabelLinesAreRejectedNamingFileAndLine) {
  const std::string out = TempPath("deep.jsonl");
  for (const std::string& line : {std::string(60000, '['), std::string(100000, '['),
                                  std::string(kMaxLabelLineBytes, ' ') + "{}"}) {
    WriteText(out, line + "\n");
    try {
      LabelSession session(RobotModel::Paper(), TestMap(), Options(out));
      ADD_FAILURE();
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind("label file '" + out + "' line 1: ", 0), 0u) << msg;
      EXPECT_LT(msg.size(), out.size() + 150) << msg;
    }
    EXPECT_EQ(Slurp(out), line + "\n");
  }
}

TEST(LabelSession, ValidatesOptions) {
  const std::string out = TempPath("options.jsonl");
  LabelSessionOptions o = Options(out);
  o.expert_name = "two words";
  EXPECT_THROW(o.Validate(), InputError);
  o.expert_name = "ok";
  o.target_groups = 0;
  EXPECT_THROW(o.Validate(), InputError);
  o.target_groups = 1;
  o.labels_path = "";
  EXPECT_THROW(o.Validate(), InputError);
  // An output in a missing folder fails at start, naming the file.
  LabelSessionOptions bad = Options("/nonexistent-folder/labels.jsonl");
  try {
    LabelSession session(RobotModel::Paper(), TestMap(), bad);
    ADD_FAILURE() << "started with an unwritable output";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-folder/labels.jsonl"), std::string::npos)
        << e.what();
  }
}

TEST(GroupView, CandidatesLegsAndPatchAgreeWithTheMap) {
  const RobotModel model = RobotModel::Paper();
  const TrainingGroup group = SamplerGroups(1)[0];
  SelectionOptions selection;
  const auto j = GroupViewToJson(model, TestMap(), group, 0, selection);
  EXPECT_EQ(j["leg"], std::string(LegName(group.leg)));
  EXPECT_DOUBLE_EQ(j["heading_deg"].get<double>(), RadToDeg(group.pose.heading_rad));
  ASSERT_EQ(j["candidates"].size(), 4u);
  const auto& patch = j["patch"];
  const int i0 = patch["first_cell"][0], j0 = patch["first_cell"][1];
  const int cols = patch["cols"], rows = patch["rows"], stride = patch["stride"];
  ASSERT_EQ(stride, 1);
  ASSERT_EQ(patch["heights"].size(), static_cast<std::size_t>(cols * rows));
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& c = j["candidates"][k];
    EXPECT_EQ(c["color"], std::string(kCandidateColorNames[k]));
    const CellIndex cell = group.cells[k];
    const double z = *TestMap().elevation(cell);
    EXPECT_DOUBLE_EQ(c["position"][0].get<double>(), group.p_W_candidates[k].x());
    EXPECT_DOUBLE_EQ(c["position"][1].get<double>(), group.p_W_candidates[k].y());
    EXPECT_DOUBLE_EQ(c["position"][2].get<double>(), z);
    // The candidate lies inside the patch and the patch holds its elevation (to 1e-5 m).
    const int pi = cell.i - i0, pj = cell.j - j0;
    ASSERT_TRUE(pi >= 0 && pi < cols && pj >= 0 && pj < rows);
    EXPECT_NEAR(patch["heights"][static_cast<std::size_t>(pj * cols + pi)].get<double>(), z,
                0.6e-5);
    // Pool "selectable": every candidate is reachable, and the drawn leg ends on it.
    ASSERT_TRUE(c["reachable"].get<bool>()) << c["ik"];
    const auto& foot = c["segments"]["foot"];
    EXPECT_NEAR(foot[0].get<double>(), group.p_W_candidates[k].x(), 1e-9);
    EXPECT_NEAR(foot[1].get<double>(), group.p_W_candidates[k].y(), 1e-9);
    EXPECT_NEAR(foot[2].get<double>(), z, 1e-9);
    const auto& hip = c["segments"]["hip"];
    const Eigen::Vector3d hip_W = HipPositionInWorld(model, group.leg, group.pose, group.body_z_W);
    EXPECT_NEAR(hip[0].get<double>(), hip_W.x(), 1e-9);
    EXPECT_NEAR(hip[2].get<double>(), hip_W.z(), 1e-9);
    const JointAngles q =
        JointAngles::FromDegrees(c["joints_deg"][0].get<double>(), c["joints_deg"][1].get<double>(),
                                 c["joints_deg"][2].get<double>());
    EXPECT_TRUE(WithinLimits(model, q));
    for (int f = 0; f < kFeatureCount; ++f) {
      EXPECT_EQ(c["features"][static_cast<std::size_t>(f)].get<double>(), group.features[k][f]);
    }
    EXPECT_DOUBLE_EQ(c["forward_m"].get<double>(), group.features[k][kForward]);
  }
  EXPECT_EQ(j["stance"].size(), 3u);
  // A small cell budget coarsens the patch instead of cutting it.
  GroupViewOptions coarse;
  coarse.max_patch_cells = 1000;
  const MapPatch p = GroupPatch(model, TestMap(), group, selection, coarse);
  EXPECT_GT(p.stride, 1);
  EXPECT_LE(p.cols * p.rows, 1000);
}

}  // namespace
}  // namespace foothold
