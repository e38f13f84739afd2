// libFuzzer target: a URDF robot (ParseUrdfRobot, the reader behind --robot X.urdf and the
// shipped robots). The input is a stance file and a URDF separated by a line "===": without one,
// the whole input is the URDF with a fixed stance. A robot read must answer its own kinematics:
// forward kinematics of its nominal stance is finite and the inverse kinematics of that foot
// solves (closed-form legs). The XML nesting scan that guards the XML parser's recursion is
// checked on the URDF text too: the scan of any text ends, and of a prefix is never deeper than
// of the text. Finds: a crash, an exception other than InputError, or a robot whose stance does
// not round trip.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "foothold/base/error.h"
#include "foothold/robot/urdf_robot.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace foothold;
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::string stance = "urdf: fuzz.urdf\nnominal_joints_deg: [0, 45, -90]\n", urdf = input;
  const std::size_t split = input.find("\n===\n");
  if (split != std::string::npos) {
    stance = input.substr(0, split);
    urdf = input.substr(split + 5);
  }
  // A text and its prefix: the prefix's scan may stop where the text's does not, but never
  // reads deeper (both scans stop at the same places up to the prefix's end).
  const XmlNesting whole = ScanXmlNesting(urdf, kMaxUrdfDepth);
  if (whole.unterminated.empty()) {
    const XmlNesting prefix = ScanXmlNesting(std::string_view(urdf).substr(0, urdf.size() / 2));
    if (prefix.depth > whole.depth) std::abort();
  }
  UrdfRobot robot;
  try {
    robot = ParseUrdfRobot(stance, urdf, "fuzz.stance.yaml", "fuzz.urdf");
  } catch (const InputError&) {
    return 0;  // a bad description, told as such
  }
  for (Leg leg : kAllLegs) {
    const SerialLeg& chain = robot.leg(leg).chain;
    const Eigen::Vector3d foot = chain.Foot(chain.nominal());
    if (!foot.allFinite()) std::abort();
    const IkResult ik = chain.SolveIk(foot, chain.nominal());
    // The closed form solves every foot its forward kinematics gives (the numeric solver may
    // not converge on a contrived leg; that is an answer, not a finding).
    if (chain.closed_form() && ik.all_solutions.empty()) std::abort();
  }
  return 0;
}
