#pragma once
/// @file
/// A quadruped read from its URDF and a stance file (docs/ROBOT.md, "URDF robots"): the four
/// legs as SerialLegs, their collision shapes as capsules and spheres, the trunk, the foot
/// spheres and the default stance.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/base/leg.h"
#include "foothold/robot/leg_shapes.h"
#include "foothold/robot/serial_leg.h"

namespace foothold {

/// The mass properties of one link, at zero joint angles in B.
struct LinkInertia {
  std::string link;                                    ///< The URDF link.
  Leg leg{Leg::kLF};                                   ///< Its leg, when body > 0.
  int body{0};                                         ///< 0 = trunk, 1..3 = moves with that joint.
  double mass_kg{0.0};                                 ///< Mass [kg].
  Eigen::Vector3d com_B{0.0, 0.0, 0.0};                ///< Centre of mass [m].
  Eigen::Matrix3d inertia_B{Eigen::Matrix3d::Zero()};  ///< Inertia about the CoM, B axes [kg m^2].
};

/// Gait and servo numbers of a URDF robot: the stance file's optional `gait:` mapping
/// (docs/SIMULATION.md, "The gait keys"). A key left out is scaled from the paper's robot by
/// the walk and the simulated robot (robot_mjcf.h, trial.h).
struct UrdfGait {
  std::optional<double> stride_m;                   ///< `stride`: advance per crawl cycle [m].
  std::optional<double> swing_height_m;             ///< `swing_height`: swing apex clearance [m].
  std::optional<double> min_swing_height_m;         ///< `min_swing_height`: least clearance [m].
  std::optional<double> stability_margin_m;         ///< `stability_margin`: CoM margin [m].
  std::optional<double> max_raise_m;                ///< `max_raise`: trunk height change [m].
  std::optional<double> touchdown_force_N;          ///< `touchdown_force`: contact force [N].
  std::optional<double> servo_kp_Nm_per_rad;        ///< `servo_kp`: servo gain [N m/rad].
  std::optional<double> servo_damping_Nms_per_rad;  ///< `servo_damping`: [N m s/rad].
  std::optional<double> armature_kgm2;              ///< `armature`: rotor inertia [kg m^2].
  std::optional<double> max_torque_Nm;              ///< `max_torque`: servo torque limit [N m].
};

/// Largest value of any `gait:` key (a length in m, a force in N, a gain in N m/rad, ...): 1e6,
/// beyond every legged robot's numbers (the paper's servo gain is 2e4 N m/rad), so a typo of
/// many digits is an error rather than a simulation that explodes.
inline constexpr double kMaxGaitValue = 1e6;

/// One leg of a URDF robot.
struct UrdfLeg {
  std::string foot_link;  ///< The foot link's name.
  SerialLeg chain;        ///< The leg to the centre of its foot sphere.
  SerialLeg link_chain;   ///< The same leg to the foot link's origin (fk/ik's `foot_body`).
  std::vector<LegCapsule> shapes;             ///< Collision shapes of its moving links.
  Eigen::Vector2d default_foot_xy{0.0, 0.0};  ///< Default foothold offset in B (x, y) [m].
};

/// A quadruped read from a URDF and its stance file.
struct UrdfRobot {
  std::string name;         ///< "go1", "anymal_c" for a named robot, else the URDF's robot name.
  std::string urdf_path;    ///< The URDF read.
  std::string stance_path;  ///< The stance file read; empty when the stance was proposed.
  /// True when the URDF was read without a stance file and the stance is ProposeStance's
  /// (stance_proposal.h; ReadUrdfRobotWithoutStance).
  bool stance_proposed{false};
  /// How a proposed stance was chosen, one sentence per leg (StanceProposal::notes).
  std::vector<std::string> stance_notes;
  std::string root_link;  ///< The URDF's root link: its frame is the body frame B.
  std::array<std::optional<UrdfLeg>, 4> legs;         ///< Indexed by LegIndex.
  Eigen::Vector3d trunk_half_extents{0.0, 0.0, 0.0};  ///< Trunk box half sizes in B [m].
  Eigen::Vector3d trunk_center_B{0.0, 0.0, 0.0};      ///< Trunk box centre in B [m].
  double body_height_m{0.0};          ///< Height of B's origin above flat ground in the stance [m].
  double foot_radius_m{0.0};          ///< Radius of the foot spheres [m].
  std::vector<LinkInertia> inertias;  ///< Every link with a mass.
  UrdfGait gait;                      ///< The stance file's `gait:` keys.
  std::vector<std::string> warnings;  ///< What was read but not used (meshes, ...).
  /// Links that are neither the trunk (fixed to the root link) nor part of a leg, each with why
  /// ("moves with joint 'head_joint', not a leg's"), in the URDF's link order by name.
  std::vector<std::string> skipped_links;

  /// The leg `leg` (always present in a loaded robot).
  const UrdfLeg& leg(Leg leg) const { return *legs[LegIndex(leg)]; }
};

/// Largest URDF or stance file read [bytes]: the ANYmal C description is 70 KB; 16 MiB bounds
/// the memory a wrong file can take.
inline constexpr std::size_t kMaxUrdfFileBytes = 16 * 1024 * 1024;
/// Deepest XML element nesting a URDF may have: a URDF nests about 5 levels (robot, link,
/// collision, geometry, box); 100 bounds the XML parser's recursion.
inline constexpr int kMaxUrdfDepth = 100;

/// What ScanXmlNesting found in XML text.
struct XmlNesting {
  /// Deepest element nesting: the most elements on one path from the document to an element,
  /// that element included (a self-closing `<box/>` inside four open elements is level 5).
  int depth{0};
  /// Line (from 1) of the first start tag deeper than the scan's max_depth; 0 when none is.
  int too_deep_line{0};
  /// Non-empty when the text ends inside a construct that the XML parser would read past the
  /// end of the text to close: "a comment", "a CDATA section", "an attribute value", "an XML
  /// declaration", "a multi-byte character".
  std::string unterminated;
  /// Line (from 1) where that construct begins; 0 when none.
  int unterminated_line{0};
};

/// The element nesting of XML text as the URDF reader's XML parser (TinyXML 2.6) reads it, in one
/// linear pass without recursion, so the depth is known before the parser, which recurses once
/// per level, runs. Reads what the parser reads: start tags with their attributes (a quoted
/// value, either quote, may hold `>`, `/>` or `<`), self-closing tags, end tags (an end tag
/// that does not close the open element stops the parser, and the scan), comments `<!-- -->`
/// and CDATA sections `<![CDATA[ ]]>` (whose `<a>` are text), the declaration `<?xml ...?>`, and
/// every other `<!...>` (a DOCTYPE) or `<?...>` (a processing instruction) up to its first `>`,
/// as the parser ends them; in UTF-8 (a byte order mark, or the declaration's encoding) a
/// multi-byte character inside a value or text is read whole, as the parser does. It stops
/// where the parser stops: at the text's first NUL byte, at text outside every element, or at
/// an end tag naming another element. Past max_depth levels the end tags' names are no longer
/// checked (the text is refused anyway), so `depth` counts the levels of the text's tags.
XmlNesting ScanXmlNesting(std::string_view text, int max_depth = kMaxUrdfDepth);
/// Most links a URDF may have: ANYmal C has 77; 2,000 bounds the tree walk's recursion and work.
inline constexpr std::size_t kMaxUrdfLinks = 2000;

/// Reads a robot from a stance file (YAML, docs/ROBOT.md "The stance file"), which names its
/// URDF. Throws InputError naming the file and the element for: a URDF that is not XML, whose
/// joints do not make its links a tree (a link with two parent joints, a loop), or that
/// urdfdom rejects (a revolute joint without limits among them), a broken chain, other than four
/// legs, a leg of other than three revolute joints, a foot link that is not a leaf, two legs on
/// one corner, a stance key that is unknown or names a leg or link the URDF lacks, a foot without
/// a sphere and no foot_radius, a `gait:` key that is unknown or not a number in
/// (0, kMaxGaitValue] (lengths at most kMaxRobotLengthM).
UrdfRobot ReadUrdfRobot(const std::string& stance_path);

/// As ReadUrdfRobot, from the stance file's and the URDF's text (the stance's `urdf` key is
/// read but not followed); the paths name them in messages. Each text at most
/// kMaxUrdfFileBytes.
UrdfRobot ParseUrdfRobot(const std::string& stance_text, const std::string& urdf_text,
                         const std::string& stance_path, const std::string& urdf_path);

/// Reads a robot from its URDF alone: the feet found as for a stance file without `feet`, the
/// foot radius from the foot spheres, and the stance proposed (ProposeStance, stance_proposal.h;
/// stance_proposed is set). Throws InputError as ReadUrdfRobot, and as ProposeStance when a leg
/// cannot stand; for a foot without a sphere (no foot_radius can be given).
UrdfRobot ReadUrdfRobotWithoutStance(const std::string& urdf_path);

/// As ReadUrdfRobotWithoutStance, from the URDF's text; the path names it in messages.
UrdfRobot ParseUrdfRobotWithoutStance(const std::string& urdf_text, const std::string& urdf_path);

/// The default footholds of a stance are lopsided (a warning) when their centre lies farther
/// than this share of the front-hind hip distance from the hips' centre, along x or y: 1 %,
/// 6 mm on ANYmal C (hips 0.6 m apart), whose hind legs given the front legs' joint angles put
/// the centre 1.2 cm forward. A symmetric stance (the shipped ones) puts it within 1e-6 m.
inline constexpr double kLopsidedStanceShare = 0.01;

/// The stance file of a URDF given alone: `X.urdf` -> `X.stance.yaml` beside it.
std::string StanceFileFor(const std::string& urdf_path);

/// The directory of the shipped robots: the first "robots" folder of ShippedDataPlaces
/// (shipped_data.h; the source tree's data/robots for a program of the build tree, else
/// <prefix>/share/foothold/robots found at run time). InputError naming every place searched when
/// none exists.
std::string ShippedRobotsDir();

/// The names of the shipped robots ("anymal_c", "go1", "paper").
std::vector<std::string> ShippedRobotNames();

}  // namespace foothold
