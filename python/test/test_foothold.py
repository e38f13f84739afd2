"""Tests of the foothold Python module against analytic ground truth, the paper's tables, the
C++ command line and the real scans in the shared data folder.

Environment (set by CTest, see python/CMakeLists.txt):
  PYTHONPATH                 folder holding the built module
  FOOTHOLD_CLI               the built `foothold` program (tests that need it fail if it is missing)
  FOOTHOLD_SHARED_DATA_DIR   folder with the real terrain scans
"""

import json
import math
import os
import subprocess
import tempfile
import unittest
import warnings

import numpy as np

import foothold

CLI = os.environ.get("FOOTHOLD_CLI", "")
DATA_DIR = os.environ.get("FOOTHOLD_SHARED_DATA_DIR", "")


def cli_program():
    """The foothold program: skips the test when FOOTHOLD_CLI is unset, fails if it is missing."""
    if not CLI:
        raise unittest.SkipTest("FOOTHOLD_CLI is not set")
    if not os.path.exists(CLI):
        raise AssertionError(f"FOOTHOLD_CLI={CLI} does not exist; build the `foothold` target")
    return CLI


def run_cli(*args):
    """Runs the foothold program with --json and returns its parsed output."""
    done = subprocess.run([cli_program(), *args, "--json"], capture_output=True, text=True,
                          check=False)
    if done.returncode != 0:
        raise AssertionError(f"foothold {' '.join(args)} failed: {done.stderr}")
    return json.loads(done.stdout)


def grid_points(x_range, y_range, step, height):
    """Points on a regular lattice at the given step [m] with z = height(x, y), shape (N, 3)."""
    xs = np.arange(x_range[0], x_range[1], step)
    ys = np.arange(y_range[0], y_range[1], step)
    x, y = np.meshgrid(xs, ys, indexing="xy")
    return np.column_stack([x.ravel(), y.ravel(), height(x, y).ravel()])


class TempDirTest(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="foothold_py_")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()


class CoreTest(unittest.TestCase):
    def test_legs_and_feature_names(self):
        self.assertEqual(foothold.LEGS, ("LF", "RF", "LB", "RB"))
        self.assertEqual(len(foothold.FEATURE_NAMES), 11)
        self.assertEqual(foothold.FEATURE_NAMES[0], "curvature_2cm")
        self.assertEqual(foothold.FEATURE_NAMES[10], "forward")

    def test_input_error_is_a_value_error(self):
        self.assertTrue(issubclass(foothold.InputError, ValueError))
        self.assertTrue(issubclass(foothold.InternalError, RuntimeError))

    def test_heading_needs_exactly_one_unit(self):
        with self.assertRaisesRegex(foothold.InputError, "exactly one of heading_deg"):
            foothold.default_footholds((1.5, 1.43))
        with self.assertRaisesRegex(foothold.InputError, "exactly one of heading_deg"):
            foothold.default_footholds((1.5, 1.43), heading_deg=0.0, heading_rad=0.0)
        pose = foothold.BodyPose2((1.0, 2.0), heading_deg=90.0)
        self.assertAlmostEqual(pose.heading_rad, math.pi / 2, places=15)
        np.testing.assert_allclose(pose.direction, [0.0, 1.0], atol=1e-15)
        np.testing.assert_array_equal(pose.center, [1.0, 2.0])

    def test_bad_leg_names_the_argument(self):
        with self.assertRaisesRegex(foothold.InputError, "leg.*'XX'"):
            foothold.foot_in_body("XX", [0.0, 60.0, 110.0])
        with self.assertRaisesRegex(foothold.InputError, "leg"):
            foothold.foot_in_body(3, [0.0, 60.0, 110.0])


class RobotTest(unittest.TestCase):
    def test_table6_default_footholds(self):
        feet = foothold.default_footholds((1.50, 1.43), heading_deg=0.0)
        # Table 6 of the paper, metres and 1 cm cells at origin (0, 0).
        np.testing.assert_allclose(
            feet, [[1.98, 1.73], [2.01, 1.13], [1.02, 1.73], [0.99, 1.13]], atol=1e-12)
        grid = foothold.GridGeometry((0.0, 0.0), 0.01, 300, 300)
        np.testing.assert_array_equal(
            grid.cell_indices(feet), [[198, 173], [201, 113], [102, 173], [99, 113]])
        np.testing.assert_allclose(
            foothold.default_foothold("RB", (1.50, 1.43), heading_rad=0.0), [0.99, 1.13],
            atol=1e-12)

    def test_default_footholds_match_the_cli(self):
        out = run_cli("footholds", "--center", "0.3,-1.2", "--heading", "37")
        feet = foothold.default_footholds((0.3, -1.2), heading_deg=37.0)
        for k, leg in enumerate(foothold.LEGS):
            np.testing.assert_allclose(feet[k], out[leg]["xy"], rtol=0, atol=1e-15)

    def test_table2_joint_limits(self):
        limits = foothold.RobotModel.paper().joint_limits_deg
        np.testing.assert_array_equal(
            limits, [[-42.6426, 31.0461], [14.1359, 120.3034], [81.5307, 180.7252]])

    def test_fk_ik_round_trip(self):
        rng = np.random.default_rng(7)
        model = foothold.RobotModel.paper()
        lo, hi = model.joint_limits_deg[:, 0], model.joint_limits_deg[:, 1]
        q = lo + (hi - lo) * rng.uniform(0.05, 0.95, size=(50, 3))
        feet = foothold.foot_in_hip(q)
        self.assertEqual(feet.shape, (50, 3))
        for k in range(len(q)):
            ik = foothold.inverse_kinematics("RB", feet[k], reference_deg=q[k])
            self.assertTrue(ik.ok, ik.failure)
            np.testing.assert_allclose(ik.joints_deg, q[k], atol=1e-7)
            np.testing.assert_allclose(foothold.foot_in_hip(ik.joints_deg), feet[k], atol=1e-12)
        # Body frame, every leg.
        for leg in foothold.LEGS:
            p_body = foothold.foot_in_body(leg, q[0])
            ik = foothold.inverse_kinematics(leg, p_body, frame="body", reference_deg=q[0])
            np.testing.assert_allclose(ik.joints_deg, q[0], atol=1e-7)

    def test_fit_body_tilts_the_trunk_to_the_support_plane(self):
        heights = np.fromfunction(lambda j, i: 0.2 * (i + 0.5) * 0.01, (200, 300))
        emap = foothold.ElevationMap.from_heights(heights, resolution_m=0.01, origin=(0.0, 0.0))
        r = foothold.select_footholds(emap, "paper", (1.5, 1.0), heading_deg=0.0, fit_body=True)
        self.assertAlmostEqual(r.pose.pitch_rad, -math.atan(0.2), delta=5e-3)
        self.assertAlmostEqual(r.pose.roll_rad, 0.0, delta=5e-3)
        self.assertAlmostEqual(r.body_z, 0.3 + 0.62 * math.sqrt(1.04), delta=0.01)
        with self.assertRaises(foothold.InputError):
            foothold.select_footholds(emap, "paper", (1.5, 1.0), heading_deg=0.0, fit_body=True,
                                      pitch_deg=5.0)

    def test_a_bare_urdf_with_a_proposed_stance_and_its_summary(self):
        go1 = foothold.RobotModel.load("go1")
        urdf = go1.kinematics_source[len("the URDF '"):-1]
        with tempfile.TemporaryDirectory() as folder:
            bare = os.path.join(folder, "robot.urdf")
            with open(urdf) as src, open(bare, "w") as dst:
                dst.write(src.read())
            with self.assertRaises(foothold.InputError):
                foothold.RobotModel.load(bare)
            model = foothold.RobotModel.load(bare, propose_stance=True)
            q = [2.0, 45.0, -95.0]
            np.testing.assert_array_equal(foothold.foot_in_body("RB", q, model=model),
                                          foothold.foot_in_body("RB", q, model=go1))
            summary = model.summary()
            self.assertTrue(summary["stance_proposed"])
            self.assertEqual(summary["legs"]["RB"]["foot_link"], "RR_foot")
            self.assertEqual(len(summary["legs"]["RB"]["joints"]), 3)
        self.assertFalse(go1.summary()["stance_proposed"])
        self.assertEqual(foothold.RobotModel.paper().summary()["kinematics"], "eq1")

    def test_a_urdf_robot_by_name(self):
        go1 = foothold.RobotModel.load("go1")
        self.assertTrue(go1.is_urdf)
        self.assertFalse(foothold.RobotModel.paper().is_urdf)
        self.assertEqual(foothold.RobotModel.paper().kinematics_source,
                         "the paper's kinematics (Eq. 1)")
        self.assertTrue(go1.kinematics_source.startswith("the URDF '"))
        self.assertTrue(go1.kinematics_source.endswith("go1.urdf'"))
        self.assertEqual(go1.joint_names("LF"), ("FL_hip_joint", "FL_thigh_joint", "FL_calf_joint"))
        np.testing.assert_allclose(go1.leg_joint_limits_deg("RB")[2],
                                   np.degrees([-2.818, -0.888]), atol=1e-12)
        # The stance: the foot under the thigh joint, the foot sphere's lowest point 2 cm lower.
        q = [0.0, 51.5662, -103.1324]
        foot = foothold.foot_in_body("LF", q, model=go1)
        np.testing.assert_allclose(foot, [0.1881, 0.12675, -2 * 0.213 * np.cos(np.radians(51.5662)) - 0.02],
                                   atol=1e-12)
        ik = foothold.inverse_kinematics("LF", foot, frame="body", model=go1)
        self.assertTrue(ik.ok, ik.failure)
        np.testing.assert_allclose(ik.joints_deg, q, atol=1e-7)
        self.assertTrue(foothold.within_limits(q, model=go1, leg="LF"))
        with self.assertRaises(foothold.InputError):
            foothold.within_limits(q, model=go1)
        with self.assertRaises(foothold.InputError):
            foothold.inverse_kinematics("LF", foot, frame="hip", model=go1)
        links = {c["link"] for c in go1.leg_capsules("LF", q)}
        self.assertIn("FL_calf", links)
        paper = foothold.RobotModel.paper()
        self.assertEqual([c["radius"] for c in paper.leg_capsules("RB", [-11.4, 53.5, 110.4])],
                         [paper.rod_radius, paper.thigh_radius, paper.shank_radius])

    def test_same_joints_give_symmetric_feet(self):
        q = [-5.0, 60.0, 115.0]
        lf, rf, lb, rb = (foothold.foot_in_body(leg, q) for leg in foothold.LEGS)
        np.testing.assert_allclose(lf, rb * [-1, -1, 1], atol=1e-12)
        np.testing.assert_allclose(rf, rb * [-1, 1, 1], atol=1e-12)
        np.testing.assert_allclose(lb, rb * [1, -1, 1], atol=1e-12)

    def test_fk_matches_the_cli(self):
        out = run_cli("fk", "--leg", "LF", "--joints", "-11.4,53,110")
        np.testing.assert_allclose(foothold.foot_in_hip([-11.4, 53, 110]), out["foot"], atol=1e-15)
        np.testing.assert_allclose(
            foothold.foot_in_body("LF", [-11.4, 53, 110]), out["foot_body"], atol=1e-15)

    def test_ik_failure_gives_none_and_the_cli_reason(self):
        ik = foothold.inverse_kinematics("LF", [0.9, 0.0, -0.2])
        self.assertFalse(ik.ok)
        self.assertIsNone(ik.joints_deg)
        self.assertEqual(ik.failure_kind, "out_of_reach")
        self.assertTrue(ik.failure.startswith("out of reach"), ik.failure)
        # `foothold ik` exits 1 and prints the same sentence.
        done = subprocess.run(
            [cli_program(), "ik", "--leg", "LF", "--foot", "0.9,0,-0.2", "--json"],
            capture_output=True, text=True, check=False)
        self.assertEqual(done.returncode, 1)
        self.assertEqual(json.loads(done.stdout)["reason"], ik.failure)

    def test_default_stance_joints(self):
        # kinematics.h (rounded): alpha -11.4, beta 53.5 (right) / 50.4 (left), gamma 110.4 deg.
        model = foothold.RobotModel.paper()
        for leg in foothold.LEGS:
            xy = foothold.default_foothold(leg, (0.0, 0.0), heading_deg=0.0)
            ik = foothold.inverse_kinematics(
                leg, [xy[0], xy[1], -model.body_height], frame="body")
            self.assertTrue(ik.ok, ik.failure)
            beta = 53.5 if leg in ("RF", "RB") else 50.4
            np.testing.assert_allclose(ik.joints_deg, [-11.4, beta, 110.4], atol=0.2)
            np.testing.assert_allclose(foothold.foot_in_body(leg, ik.joints_deg),
                                       [xy[0], xy[1], -model.body_height], atol=1e-12)

    def test_robot_model_file_round_trip(self):
        with tempfile.TemporaryDirectory() as tmp:
            model = foothold.RobotModel.paper()
            model.d = 0.32
            model.gamma_range_deg = (80.0, 181.0)
            path = os.path.join(tmp, "robot.json")
            model.save(path)
            back = foothold.RobotModel.load(path)
            self.assertEqual(back.d, 0.32)
            self.assertEqual(back.gamma_range_deg, (80.0, 181.0))
            np.testing.assert_allclose(
                foothold.foot_in_hip([0, 60, 120], model=back),
                foothold.foot_in_hip([0, 60, 120], model=model), atol=0)
            missing = os.path.join(tmp, "nope.yaml")
            with self.assertRaisesRegex(foothold.InputError, "nope.yaml"):
                foothold.RobotModel.load(missing)


class PointCloudAndMapTest(TempDirTest):
    def test_real_clouds_load_with_the_io_test_counts(self):
        if not DATA_DIR:
            self.skipTest("FOOTHOLD_SHARED_DATA_DIR is not set")
        # The counts and formats src/io/test/point_cloud_io_test.cc pins for the same files.
        for name, fmt, count in [
            ("anymal_ori_entrance_stair_climb_06.pcd", "pcd-binary_compressed", 107772),
            ("terrain_med.pcd", "pcd-binary", 68913),
        ]:
            cloud = foothold.read_point_cloud(os.path.join(DATA_DIR, "plane_seg", name))
            self.assertEqual(cloud.format, fmt)
            self.assertEqual(cloud.points_read, count)
            self.assertEqual(cloud.dropped_nonfinite, 0)
            self.assertEqual(cloud.points.shape, (count, 3))
            self.assertEqual(cloud.points.dtype, np.float64)
        # terrain_med bounds as pinned by the io test.
        np.testing.assert_allclose(cloud.points.min(axis=0), [-2.4913, -2.5345, -1.8792], atol=1e-4)
        np.testing.assert_allclose(cloud.points.max(axis=0), [3.9282, 3.5816, 1.4764], atol=1e-4)
        emap, stats = foothold.build_elevation_map(cloud.points, resolution_m=0.02)
        self.assertEqual(stats.points_in, 68913)
        self.assertEqual(stats.points_used, 68913)
        self.assertEqual(int(emap.point_counts().sum()), 68913)

    def test_missing_and_broken_files_raise_input_error_naming_the_file(self):
        missing = os.path.join(self.tmp, "absent.pcd")
        with self.assertRaisesRegex(foothold.InputError, "absent.pcd"):
            foothold.read_point_cloud(missing)
        broken = os.path.join(self.tmp, "broken.map")
        with open(broken, "wb") as f:
            f.write(b"not a map")
        with self.assertRaisesRegex(foothold.InputError, "broken.map"):
            foothold.ElevationMap.load(broken)
        bad_weights = os.path.join(self.tmp, "bad_weights.json")
        with open(bad_weights, "w") as f:
            f.write("{]")
        with self.assertRaisesRegex(foothold.InputError, "bad_weights.json"):
            foothold.CostWeights.load(bad_weights)
        bad_labels = os.path.join(self.tmp, "bad_labels.jsonl")
        with open(bad_labels, "w") as f:
            f.write('{"leg":"LF"}\n')
        with self.assertRaisesRegex(foothold.InputError, "bad_labels.jsonl"):
            foothold.read_label_groups(bad_labels)

    def test_point_cloud_write_read_round_trip(self):
        rng = np.random.default_rng(3)
        points = rng.normal(size=(100, 3))
        for ext in ("pcd", "ply", "xyz", "csv"):
            path = os.path.join(self.tmp, "cloud." + ext)
            foothold.write_point_cloud(path, points)
            back = foothold.read_point_cloud(path)
            np.testing.assert_array_equal(back.points, points)

    def test_map_of_a_lattice(self):
        # Two points in each of 20 x 10 cells of 1 cm: heights 0.1 and 0.3 -> mean 0.2 (Eq. 10).
        xs = np.arange(20) * 0.01 + 0.003
        ys = np.arange(10) * 0.01 + 0.004
        x, y = np.meshgrid(xs, ys)
        low = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 0.1)])
        high = low + [0.004, 0.004, 0.2]
        points = np.vstack([low, high])
        emap, stats = foothold.build_elevation_map(points, resolution_m=0.01, origin=(0.0, 0.0))
        self.assertEqual(stats.points_used, 400)
        self.assertEqual(emap.shape, (10, 20))
        self.assertEqual((emap.rows, emap.cols), (10, 20))
        np.testing.assert_array_equal(emap.origin, [0.0, 0.0])
        self.assertEqual(emap.resolution, 0.01)
        np.testing.assert_allclose(emap.elevation(), 0.2, atol=1e-12)
        np.testing.assert_array_equal(emap.point_counts(), 2)
        self.assertTrue(emap.valid().all())
        self.assertEqual(emap.cell_at((0.155, 0.072)), (15, 7))
        self.assertIsNone(emap.cell_at((-0.001, 0.05)))
        np.testing.assert_allclose(emap.cell_center((15, 7)), [0.155, 0.075], atol=1e-15)
        np.testing.assert_allclose(
            emap.cell_centers(np.array([[0, 0], [19, 9]])), [[0.005, 0.005], [0.195, 0.095]],
            atol=1e-15)
        self.assertAlmostEqual(emap.elevation_at((0.05, 0.05)), 0.2, places=12)
        self.assertIsNone(emap.elevation_at((5.0, 5.0)))
        # A hole: drop cell (4, 2); its elevation is NaN, its count 0.
        keep = ~((np.floor(points[:, 0] / 0.01) == 4) & (np.floor(points[:, 1] / 0.01) == 2))
        holed, _ = foothold.build_elevation_map(points[keep], origin=(0.0, 0.0))
        self.assertTrue(math.isnan(holed.elevation()[2, 4]))
        self.assertEqual(holed.point_counts()[2, 4], 0)
        self.assertEqual(holed.valid_cell_count, 199)
        # The hole is filled into the filled layer, never into the measured one.
        self.assertEqual(holed.filled_cell_count, 1)
        self.assertEqual(holed.fill_holes_m, 0.1)
        self.assertEqual(holed.source()[2, 4], 2)
        self.assertEqual(int((holed.source() == 1).sum()), 199)
        self.assertAlmostEqual(holed.filled()[2, 4], 0.2, places=12)
        self.assertTrue(math.isnan(holed.filled()[2, 3]))
        unfilled, stats = foothold.build_elevation_map(points[keep], origin=(0.0, 0.0),
                                                       fill_holes_m=0.0)
        self.assertEqual((unfilled.filled_cell_count, stats.filled_cells, stats.unknown_cells),
                         (0, 0, 1))
        # Every cell measured: not sparse, nothing suggested.
        self.assertAlmostEqual(emap.coverage()["measured_share"], 1.0, places=12)
        self.assertFalse(emap.coverage()["sparse"])
        self.assertIsNone(emap.coverage()["suggested_resolution"])
        self.assertEqual(emap.coverage()["warning"], "")
        # Every third cell along x and y: 7 x 4 of 20 x 10 cells measured, 3 cm cells measure all.
        third = (np.floor(points[:, 0] / 0.01) % 3 == 0) & (np.floor(points[:, 1] / 0.01) % 3 == 0)
        sparse, _ = foothold.build_elevation_map(points[third], origin=(0.0, 0.0))
        cov = sparse.coverage()
        self.assertTrue(cov["sparse"])
        self.assertAlmostEqual(cov["measured_share"], 28 / 200, places=12)
        self.assertAlmostEqual(cov["suggested_resolution"], 0.03, places=12)
        self.assertIn("--resolution 0.03 measures", cov["warning"])
        # Save and load: the same arrays.
        path = os.path.join(self.tmp, "lattice.map")
        holed.save(path)
        back = foothold.ElevationMap.load(path)
        np.testing.assert_array_equal(back.elevation(), holed.elevation())
        np.testing.assert_array_equal(back.point_counts(), holed.point_counts())
        np.testing.assert_array_equal(back.filled(), holed.filled())
        self.assertEqual(back.z_ref, holed.z_ref)
        # `foothold export`: numpy.load() gives the same arrays, indexed [j, i] (docs/RASTER.md).
        out_dir = os.path.join(self.tmp, "layers")
        exported = run_cli("export", path, "--out", out_dir, "--layers", "elevation,points",
                           "--format", "npy")
        self.assertEqual(exported["rows"], 10)
        layer = np.load(os.path.join(out_dir, "elevation.npy"))
        self.assertEqual(layer.dtype, np.dtype("<f8"))
        np.testing.assert_array_equal(layer, holed.elevation())
        np.testing.assert_array_equal(np.load(os.path.join(out_dir, "points.npy")),
                                      holed.point_counts())

    def test_nan_rows_are_rejected_with_the_library_message(self):
        points = np.zeros((5, 3))
        points[:, 0] = np.arange(5) * 0.01
        points[3, 2] = np.nan
        with self.assertRaisesRegex(foothold.InputError,
                                    r"points has a non-finite point.* at index 3"):
            foothold.build_elevation_map(points)

    def test_arrays_are_validated_or_converted(self):
        with self.assertRaisesRegex(foothold.InputError, r"points: expected .*\(N, 3\).*\(4, 2\)"):
            foothold.build_elevation_map(np.zeros((4, 2)))
        with self.assertRaisesRegex(foothold.InputError, "points"):
            foothold.build_elevation_map("not numbers")
        # One point at the centre of every 1 cm cell, so float32 rounding moves none of them.
        base = grid_points((0.005, 0.1), (0.005, 0.1), 0.01, lambda x, y: 0.0 * x)
        reference, _ = foothold.build_elevation_map(base, origin=(0.0, 0.0))
        self.assertTrue((reference.point_counts() == 1).all())
        # float32, Fortran order, a strided view and a list all convert.
        variants = [base.astype(np.float32), np.asfortranarray(base),
                    np.hstack([base, base])[:, :3], base.tolist()]
        for points in variants:
            emap, _ = foothold.build_elevation_map(points, origin=(0.0, 0.0))
            np.testing.assert_array_equal(emap.point_counts(), reference.point_counts())
        with self.assertRaisesRegex(foothold.InputError, "cells: expected an integer array"):
            reference.cell_centers(np.array([[0.5, 1.0]]))
        with self.assertRaisesRegex(foothold.InputError, "xy"):
            reference.cell_indices(np.array([[np.nan, 0.0]]))


class FeaturesTest(TempDirTest):
    SLOPE_DEG = 12.0

    def tilted_plane(self):
        t = math.tan(math.radians(self.SLOPE_DEG))
        # Four points per 1 cm cell, symmetric about its centre: the mean height of a cell is the
        # plane's height at its centre, so the concavity samples lie on the plane too.
        points = grid_points((0.0025, 0.40), (0.0025, 0.30), 0.005, lambda x, y: 0.2 + t * x)
        return foothold.build_elevation_map(points, origin=(0.0, 0.0))[0]

    def test_tilted_plane_has_the_known_slope(self):
        emap = self.tilted_plane()
        fm = foothold.compute_feature_map(emap, threads=2)
        self.assertEqual(fm.radii_m, (0.02, 0.05))
        normals = fm.normals()
        self.assertEqual(normals.shape, (emap.rows, emap.cols, 2, 3))
        a = math.radians(self.SLOPE_DEG)
        interior = normals[8:-8, 8:-8]  # every disk fully on the plane
        np.testing.assert_allclose(interior[..., 0], -math.sin(a), atol=1e-9)
        np.testing.assert_allclose(interior[..., 1], 0.0, atol=1e-9)
        np.testing.assert_allclose(interior[..., 2], math.cos(a), atol=1e-9)
        np.testing.assert_allclose(fm.slope_deg()[8:-8, 8:-8], self.SLOPE_DEG, atol=1e-7)
        np.testing.assert_allclose(fm.curvature()[8:-8, 8:-8], 0.0, atol=1e-9)
        self.assertTrue(fm.valid().all())
        self.assertEqual(fm.valid_count(0), emap.rows * emap.cols)
        # The feature vector: slope 12, uphill 90 + 12 walking up along +x, concavity 90 (plane).
        xi = foothold.compute_feature_vector(emap, (20, 15), leg="LF", center=(0.0, 0.0),
                                             heading_deg=0.0)
        self.assertEqual(xi.shape, (11,))
        for k in (1, 5):
            self.assertAlmostEqual(xi[k], self.SLOPE_DEG, places=7)
        for k in (2, 6):
            self.assertAlmostEqual(xi[k], 90.0, places=7)
        for k in (3, 7):
            self.assertAlmostEqual(xi[k], 90.0 + self.SLOPE_DEG, places=7)

    def test_a_single_thread_gives_the_same_map(self):
        emap = self.tilted_plane()
        one = foothold.compute_feature_map(emap, threads=1)
        two = foothold.compute_feature_map(emap, threads=2)
        np.testing.assert_array_equal(one.normals(), two.normals())
        np.testing.assert_array_equal(one.curvature(), two.curvature())

    def test_invalid_cells_are_nan_not_a_default_normal(self):
        points = np.array([[0.0, 0.0, 0.0], [0.5, 0.5, 0.0]])
        emap, _ = foothold.build_elevation_map(points)
        fm = foothold.compute_feature_map(emap)
        self.assertFalse(fm.valid().any())
        self.assertTrue(np.isnan(fm.normals()).all())
        self.assertEqual(foothold.PCA_STATUS_NAMES[fm.status()[0, 0, 0]], "too_few_points")
        self.assertIsNone(foothold.compute_feature_vector(
            emap, (0, 0), leg="LF", center=(0.0, 0.0), heading_deg=0.0))
        values, valid = foothold.evaluate_features(
            emap, (0, 0), leg="LF", center=(0.0, 0.0), heading_deg=0.0)
        self.assertFalse(valid[:8].any())
        self.assertTrue(valid[8:].all())
        self.assertTrue(np.isnan(values[:8]).all())

    def test_feature_vector_equals_foothold_probe(self):
        rng = np.random.default_rng(11)
        points = grid_points(
            (0.0, 1.2), (0.0, 1.0), 0.004,
            lambda x, y: 0.04 * np.sin(6.0 * x) * np.cos(4.0 * y) + 0.02 * (x > 0.6))
        points[:, 2] += rng.normal(scale=0.002, size=len(points))
        emap, _ = foothold.build_elevation_map(points)
        path = os.path.join(self.tmp, "bumps.map")
        emap.save(path)
        fm = foothold.compute_feature_map(emap)
        for at, center, heading in [((0.93, 0.61), (0.45, 0.31), 0.0),
                                    ((0.58, 0.44), (0.2, 0.1), 0.0),
                                    ((0.62, 0.52), (0.3, 0.2), 35.0)]:
            out = run_cli("probe", path, "--at", f"{at[0]},{at[1]}", "--heading", str(heading),
                          "--leg", "LF", "--center", f"{center[0]},{center[1]}")
            self.assertTrue(out["features_complete"])
            cell = emap.cell_at(at)
            self.assertEqual(list(cell), out["cell"])
            xi = foothold.compute_feature_vector(emap, cell, leg="LF", center=center,
                                                 heading_deg=heading)
            np.testing.assert_allclose(xi, out["features"], rtol=0, atol=1e-12)
            from_map = foothold.compute_feature_vector(emap, cell, leg="LF", center=center,
                                                       heading_deg=heading, feature_map=fm)
            np.testing.assert_allclose(from_map, out["features"], rtol=0, atol=1e-9)
            i, j = cell
            for k in range(2):
                np.testing.assert_allclose(fm.normals()[j, i, k], out["radii"][k]["normal"],
                                           rtol=0, atol=1e-9)
            self.assertEqual(int(emap.point_counts()[j, i]), out["points"])
            self.assertAlmostEqual(emap.elevation()[j, i], out["elevation"], places=12)

    def test_feature_map_of_another_grid_is_rejected(self):
        emap = self.tilted_plane()
        other, _ = foothold.build_elevation_map(np.array([[0, 0, 0], [0.1, 0.1, 0.0]]))
        fm = foothold.compute_feature_map(other)
        with self.assertRaisesRegex(foothold.InputError, "feature_map"):
            foothold.compute_feature_vector(emap, (1, 1), leg="LF", center=(0, 0),
                                            heading_deg=0, feature_map=fm)
        with self.assertRaisesRegex(foothold.InputError, r"cell: cell \(500, 1\) lies outside"):
            foothold.compute_feature_vector(emap, (500, 1), leg="LF", center=(0, 0),
                                            heading_deg=0)


class CostTest(TempDirTest):
    # Table 4 of the paper: rows are features 1..11, columns W_LF, W_RF, W_LB, W_RB.
    TABLE4 = np.array([
        [3.78e-5, 1.77e-5, 3.86e-6, 7.87e-6],
        [3.46e-4, 2.90e-4, 4.60e-4, 4.67e-4],
        [-1.91e-4, -1.95e-4, 4.83e-5, 9.17e-6],
        [1.46e-4, -3.89e-5, -1.65e-4, 1.37e-4],
        [1.88e-5, 2.99e-5, 2.63e-5, 2.58e-5],
        [3.39e-4, 3.88e-4, 3.68e-4, 4.65e-4],
        [-0.98e-4, -2.17e-4, -2.37e-5, -8.65e-6],
        [9.56e-5, 3.25e-5, -1.29e-4, -1.48e-4],
        [1.68e-5, 3.76e-6, 1.58e-5, -8.64e-6],
        [1.67e-6, -1.13e-5, -6.89e-6, -1.66e-5],
        [1.70e-6, 4.67e-6, 5.77e-6, 1.33e-5],
    ])

    def test_paper_preset_is_table4(self):
        w = foothold.CostWeights.paper()
        self.assertEqual(w.weights.shape, (4, 11))
        np.testing.assert_array_equal(w.weights, self.TABLE4.T)
        np.testing.assert_array_equal(w.for_leg("RB"), self.TABLE4[:, 3])
        self.assertIn("Table 4", w.source)
        np.testing.assert_array_equal(foothold.CostWeights.preset("paper").weights, self.TABLE4.T)

    def test_cost_is_the_dot_product(self):
        w = foothold.CostWeights.paper()
        rng = np.random.default_rng(5)
        xi = rng.normal(size=(6, 11))
        for k, leg in enumerate(foothold.LEGS):
            np.testing.assert_allclose(w.cost(leg, xi), xi @ self.TABLE4[:, k], rtol=1e-14)
            self.assertAlmostEqual(w.cost(leg, xi[0]), float(xi[0] @ self.TABLE4[:, k]), places=17)

    def test_save_load_round_trip_and_validation(self):
        rng = np.random.default_rng(9)
        w = foothold.CostWeights(rng.normal(size=(4, 11)), source="test")
        path = os.path.join(self.tmp, "w.json")
        w.save(path)
        back = foothold.CostWeights.load(path)
        np.testing.assert_array_equal(back.weights, w.weights)
        self.assertEqual(back.source, "test")
        self.assertEqual(json.loads(back.to_json())["features"], list(foothold.FEATURE_NAMES))
        with self.assertRaisesRegex(foothold.InputError, r"weights: expected .*\(4, 11\)"):
            foothold.CostWeights(np.zeros((11, 4)))
        with self.assertRaisesRegex(foothold.InputError, "weights: entry 3"):
            foothold.CostWeights(np.array([np.nan if k == 3 else 0 for k in range(44)])
                                 .reshape(4, 11))


class BoostedWeightsTest(unittest.TestCase):
    SEED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "fuzz", "corpus",
                        "boosted_weights", "paper_2_trees.json")

    @staticmethod
    def score(leg_json, xi):
        """The ensemble's score by hand: float32 features, thresholds, leaves and sum."""
        total = np.float32(leg_json["base_score"])
        for tree in leg_json["trees"]:
            nodes = tree["nodes"]
            node = nodes[0]
            while len(node) == 5:
                feature, threshold, left, right, _ = node
                node = nodes[left if np.float32(xi[feature]) < np.float32(threshold) else right]
            total = np.float32(total + np.float32(node[0]))
        return float(total)

    def test_a_boosted_file_costs_minus_its_score(self):
        w = foothold.CostWeights.load(self.SEED)
        self.assertEqual(w.model, "boosted")
        self.assertEqual(foothold.CostWeights.paper().model, "linear")
        with open(self.SEED) as f:
            j = json.load(f)
        rng = np.random.default_rng(3)
        xi = rng.uniform(0.0, 0.2, size=(20, 11))
        for leg in foothold.LEGS:
            expected = [-self.score(j["legs"][leg], row) for row in xi]
            np.testing.assert_array_equal(w.cost(leg, xi), expected)
        with self.assertRaisesRegex(foothold.InputError, "boosted model"):
            _ = w.weights
        with self.assertRaisesRegex(foothold.InputError, "boosted model"):
            w.for_leg("LF")


class SelectTest(unittest.TestCase):
    def flat_map(self):
        # One point at the centre of every 1 cm cell of [0.5, 2.5] x [0.5, 2.0] m, z = 0.
        points = grid_points((0.505, 2.5), (0.505, 2.0), 0.01, lambda x, y: 0.0 * x)
        return foothold.build_elevation_map(points, origin=(0.0, 0.0))[0]

    def test_flat_ground_chooses_the_default_foothold(self):
        emap = self.flat_map()
        # Cost = distance to the default foothold only; centre chosen so that every default
        # foothold is a cell centre (Table 6's cells, shifted half a cell).
        w = np.zeros((4, 11))
        w[:, foothold.FEATURE_NAMES.index("distance")] = 1.0
        center = (1.505, 1.435)
        feet = foothold.default_footholds(center, heading_deg=0.0)
        expected_cells = [(198, 173), (201, 113), (102, 173), (99, 113)]
        fm = foothold.compute_feature_map(emap)
        for mode in ("rect", "line"):
            for feature_map in (None, fm):
                result = foothold.select_footholds(emap, w, center, heading_deg=0.0, mode=mode,
                                                   feature_map=feature_map)
                for k, leg in enumerate(foothold.LEGS):
                    s = result[leg]
                    self.assertEqual(s.leg, leg)
                    self.assertEqual(s.chosen_cell, expected_cells[k], (mode, leg))
                    np.testing.assert_allclose(s.chosen, feet[k], atol=1e-12)
                    np.testing.assert_allclose(s.default, feet[k], atol=0)
                    self.assertAlmostEqual(s.cost, 0.0, places=9)
                    self.assertEqual(s.excluded, {
                        "invalid": 0, "curvature": 0, "unreachable": 0, "off_map": 0,
                        "filled": 0, "slope": 0, "height_spread": 0,
                        "why_invalid": {"off_map": 0, "no_height": 0, "too_few_points": 0,
                                        "degenerate": 0, "circle": 0, "uphill": 0}})
                    self.assertEqual(s.candidates, len(s.cells))
                    self.assertEqual(s.no_choice_reason, "")
                    self.assertTrue(foothold.within_limits(s.joints_deg))
                    # Flat: both slopes 0, the region's lowest averaged cost is the chosen one.
                    np.testing.assert_allclose(s.chosen_features[[1, 5]], 0.0, atol=1e-9)
                    self.assertEqual(float(s.averaged.min()), s.score)
                np.testing.assert_allclose(result.chosen, feet, atol=1e-12)
                self.assertAlmostEqual(result.body_z, 0.62, places=12)

    def test_leg_check_moves_a_back_foot_out_of_the_shank_sweep(self):
        # A 10 cm riser 7 cm in front of LB's default foothold (1.025, 1.735), across the map:
        # with a distance-only cost the plain choice stays within the shank's sweep band, the
        # checked choice is at least 8.5 cm before the riser or on its top.
        riser_x = 1.095
        points = grid_points((0.505, 2.5), (0.505, 2.0), 0.01,
                             lambda x, y: np.where(x >= riser_x, 0.10, 0.0))
        emap = foothold.build_elevation_map(points, origin=(0.0, 0.0))[0]
        w = np.zeros((4, 11))
        w[:, foothold.FEATURE_NAMES.index("distance")] = 1.0
        plain = foothold.select_footholds(emap, w, (1.505, 1.435), heading_deg=0.0,
                                          check_legs=False)
        checked, checks = foothold.select_footholds_checked(emap, w, (1.505, 1.435),
                                                            heading_deg=0.0)
        # The leg check is select_footholds' default: the same choice as the checked call.
        by_default = foothold.select_footholds(emap, w, (1.505, 1.435), heading_deg=0.0)
        np.testing.assert_allclose(by_default.chosen, checked.chosen, atol=0)
        lb = checks["LB"]
        self.assertEqual(lb["outcome"], "cleared")
        self.assertGreater(lb["by_reason"]["shank"], 0)
        self.assertEqual(lb["rejected"], sum(lb["by_reason"].values()))
        np.testing.assert_allclose(lb["unchecked"], plain["LB"].chosen, atol=0)
        self.assertGreater(riser_x - plain["LB"].chosen[0], 0.0)
        self.assertLess(riser_x - plain["LB"].chosen[0], 0.085)
        x = checked["LB"].chosen[0]
        self.assertTrue(riser_x - x >= 0.085 or x > riser_x, x)
        with self.assertRaisesRegex(foothold.InputError, "stance"):
            foothold.select_footholds_checked(emap, w, (1.505, 1.435), heading_deg=0.0,
                                              stance_travel_m=-1.0)

    def test_support_spread_counts_the_spread_of_each_cells_points(self):
        # Flat ground, but the cells of one column 3 cm ahead of LF's default foothold also hold
        # a point 3 cm lower: mean -1.5 cm, deviation 1.5 cm. Without the spread that is a 1.5 cm
        # drop in the 4.5 cm support disc, within the 2 cm tolerance, and the default foothold
        # (cost: distance alone, not averaged) is chosen; with it the drop is 4.5 cm, so LF moves
        # 2 cm back, to the nearest cell whose support disc misses the column.
        w = np.zeros((4, 11))
        w[:, foothold.FEATURE_NAMES.index("distance")] = 1.0
        center = (1.505, 1.435)
        lf = foothold.default_footholds(center, heading_deg=0.0)[0]
        band_x = lf[0] + 0.03
        flat = grid_points((0.505, 2.5), (0.505, 2.0), 0.01, lambda x, y: 0.0 * x)
        low = flat[np.abs(flat[:, 0] - band_x) < 0.001].copy()
        low[:, 2] = -0.03
        emap = foothold.build_elevation_map(np.vstack([flat, low]), origin=(0.0, 0.0))[0]
        plain = foothold.select_footholds(emap, w, center, heading_deg=0.0, average_radius_m=0.0)
        spread = foothold.select_footholds(emap, w, center, heading_deg=0.0, average_radius_m=0.0,
                                           support_spread=True)
        np.testing.assert_allclose(plain["LF"].chosen, lf, atol=1e-12)
        np.testing.assert_allclose(spread["LF"].chosen, (lf[0] - 0.02, lf[1]), atol=1e-12)
        _, checks = foothold.select_footholds_checked(emap, w, center, heading_deg=0.0,
                                                      support_spread=True)
        self.assertEqual(checks["LF"]["outcome"], "cleared")
        with self.assertRaisesRegex(foothold.InputError, "support_spread"):
            foothold.select_footholds(emap, w, center, heading_deg=0.0, check_legs=False,
                                      support_spread=True)

    def test_rect_region_size_and_line_mode(self):
        emap = self.flat_map()
        result = foothold.select_footholds(emap, "paper", (1.505, 1.435), heading_deg=0.0)
        lf = result["LF"]
        # 0.15 m ahead + 0.05 m behind by 0.10 m each side at 1 cm: about 20 x 20 cells.
        self.assertGreaterEqual(len(lf.cells), 19 * 19)
        self.assertLessEqual(len(lf.cells), 21 * 21)
        self.assertEqual(lf.features.shape, (len(lf.cells), 11))
        self.assertEqual(foothold.VERDICT_NAMES[0], "candidate")
        line = foothold.select_footholds(emap, "paper", (1.505, 1.435), heading_deg=0.0,
                                         mode="line")["LF"]
        self.assertTrue((line.cells[:, 1] == 173).all())  # the row through the default foothold
        with self.assertRaisesRegex(foothold.InputError, "mode"):
            foothold.select_footholds(emap, "paper", (1.505, 1.435), heading_deg=0.0, mode="disk")

    def test_excluded_counts_region_cells_off_the_map_as_select_json_does(self):
        # The body near the map's +x edge (2.5 m): the front legs' rectangles reach past it.
        emap = self.flat_map()
        result = foothold.select_footholds(emap, "paper", (2.2, 1.2), heading_deg=0.0)
        lf, lb = result["LF"], result["LB"]
        self.assertGreater(lf.off_map, 0)
        self.assertEqual(lf.excluded["off_map"], lf.off_map)
        self.assertGreaterEqual(lf.excluded["invalid"], lf.off_map)
        self.assertEqual(lb.excluded["off_map"], 0)
        self.assertEqual(set(lf.excluded), {"invalid", "curvature", "unreachable", "off_map",
                                            "filled", "slope", "height_spread", "why_invalid"})
        self.assertEqual(lf.excluded["why_invalid"]["off_map"], lf.off_map)
        self.assertEqual(sum(lf.excluded["why_invalid"].values()), lf.excluded["invalid"])
        # A tilted trunk: the pose is used, the counts still add up.
        tilted = foothold.select_footholds(emap, "paper", (2.2, 1.2), heading_deg=0.0,
                                           pitch_deg=-15.0, max_slope_deg=30.0)
        t = tilted["LB"]
        self.assertEqual(t.candidates + sum(v for k, v in t.excluded.items()
                                            if k not in ("off_map", "why_invalid")),
                         len(t.cells))

    def test_off_map_body_raises(self):
        emap = self.flat_map()
        with self.assertRaisesRegex(foothold.InputError, "off the map"):
            foothold.select_footholds(emap, "paper", (10.0, 10.0), heading_deg=0.0)


class LearnTest(TempDirTest):
    def synthetic_groups(self, per_leg=40, seed=21):
        """Groups ordered by a known cost w_true . xi per leg (lowest first)."""
        rng = np.random.default_rng(seed)
        w_true = rng.normal(size=(4, 11))
        legs, order, features = [], [], []
        for k, leg in enumerate(foothold.LEGS):
            for _ in range(per_leg):
                xi = rng.normal(size=(4, 11))
                legs.append(leg)
                order.append(np.argsort(xi @ w_true[k]))
                features.append(xi)
        return foothold.LabelGroups(legs, np.array(order), np.array(features)), w_true

    def test_pairwise_accuracy_of_the_true_and_reversed_cost(self):
        groups, w_true = self.synthetic_groups()
        self.assertEqual(len(groups), 160)
        right = foothold.pairwise_accuracy(groups, w_true)
        wrong = foothold.pairwise_accuracy(groups, -w_true)
        for leg in foothold.LEGS:
            self.assertEqual(right[leg], {"groups": 40, "pairs": 240, "correct": 240,
                                          "accuracy": 1.0})
            self.assertEqual(wrong[leg]["correct"], 0)

    def test_train_recovers_the_ordering_and_matches_the_cli(self):
        groups, w_true = self.synthetic_groups()
        path = os.path.join(self.tmp, "labels.jsonl")
        groups.save(path)
        read = foothold.read_label_groups(path)
        np.testing.assert_array_equal(read.features, groups.features)
        np.testing.assert_array_equal(read.order, groups.order)
        self.assertEqual(read.legs, groups.legs)
        self.assertEqual(len(read.of_leg("RB")), 40)

        weights, report = foothold.train_weights(read, folds=4, seed=3)
        accuracy = foothold.pairwise_accuracy(read, weights)
        for k, leg in enumerate(foothold.LEGS):
            self.assertGreaterEqual(report[leg]["cv_accuracy"], 0.9, leg)
            self.assertGreaterEqual(accuracy[leg]["accuracy"], 0.95, leg)
            self.assertEqual(report[leg]["groups"], 40)
            # The learned direction is the true one (the scale is free).
            w = weights.for_leg(leg)
            cosine = w @ w_true[k] / np.linalg.norm(w) / np.linalg.norm(w_true[k])
            self.assertGreater(cosine, 0.9, leg)
        self.assertEqual(weights.source, "train:" + path)
        self.assertEqual(weights.training["folds"], 4)

        out_path = os.path.join(self.tmp, "trained.json")
        cli = run_cli("train", path, "-o", out_path, "--folds", "4", "--seed", "3")
        cli_weights = foothold.CostWeights.load(out_path)
        np.testing.assert_array_equal(cli_weights.weights, weights.weights)
        for leg in foothold.LEGS:
            self.assertEqual(cli["legs"][leg]["cv_accuracy"], report[leg]["cv_accuracy"])

    def test_training_errors(self):
        groups, _ = self.synthetic_groups(per_leg=5)
        with self.assertRaisesRegex(foothold.InputError, "LF"):
            foothold.train_weights(groups)
        with self.assertRaisesRegex(foothold.InputError, "base="):
            foothold.train_weights(groups, legs=["LF"], min_groups=2, folds=2)
        weights, report = foothold.train_weights(groups, legs=["LF"], base="paper",
                                                 min_groups=2, folds=2)
        np.testing.assert_array_equal(weights.weights[1:], foothold.CostWeights.paper().weights[1:])
        self.assertEqual(list(report), ["LF"])
        with self.assertRaisesRegex(foothold.InputError, "order"):
            foothold.LabelGroups(["LF"], np.array([[0, 0, 1, 2]]), np.zeros((1, 4, 11)))
        with self.assertRaisesRegex(foothold.InputError, r"features: expected .*\(G, 4, 11\)"):
            foothold.LabelGroups(["LF"], np.array([[0, 1, 2, 3]]), np.zeros((2, 4, 11)))


class FeatureSetTest(TempDirTest):
    def test_sets_follow_the_registry(self):
        self.assertEqual(foothold.FEATURE_SETS["paper"], foothold.FEATURE_NAMES)
        ext = foothold.FEATURE_SETS["extended"]
        self.assertEqual(ext[:11], foothold.FEATURE_NAMES)
        self.assertEqual(ext[11:], ("stance_clearance", "reach_margin", "edge_ahead",
                                    "support_area", "support_margin"))
        self.assertEqual(foothold.FEATURE_UNITS["support_area"], "m^2")
        self.assertEqual(foothold.FEATURE_UNITS["slope_2cm"], "deg")

    def test_extended_weights_round_trip_and_cost(self):
        rng = np.random.default_rng(4)
        w = foothold.CostWeights(rng.normal(size=(4, 16)), features="extended")
        self.assertEqual(w.features, "extended")
        self.assertEqual(w.feature_names, foothold.FEATURE_SETS["extended"])
        path = os.path.join(self.tmp, "ext.json")
        w.save(path)
        back = foothold.CostWeights.load(path)
        self.assertEqual(back.features, "extended")
        np.testing.assert_array_equal(back.weights, w.weights)
        xi = rng.normal(size=(3, 16))
        np.testing.assert_allclose(back.cost("LB", xi), xi @ w.weights[2], rtol=1e-14)
        with self.assertRaisesRegex(foothold.InputError, r"\(4, 16\) for the extended"):
            foothold.CostWeights(np.zeros((4, 11)), features="extended")

    def test_extended_labels_train_either_set(self):
        rng = np.random.default_rng(8)
        legs, order, features = [], [], []
        w_true = rng.normal(size=(4, 16))
        for k, leg in enumerate(foothold.LEGS):
            for _ in range(30):
                xi = rng.normal(size=(4, 16))
                legs.append(leg)
                order.append(np.argsort(xi @ w_true[k]))
                features.append(xi)
        groups = foothold.LabelGroups(legs, np.array(order), np.array(features),
                                      feature_set="extended")
        self.assertEqual(groups.feature_set, "extended")
        self.assertEqual(groups.features.shape, (120, 4, 16))
        paper = groups.project("paper")
        self.assertEqual(paper.features.shape, (120, 4, 11))
        np.testing.assert_array_equal(paper.features, groups.features[:, :, :11])
        ext_w, _ = foothold.train_weights(groups, folds=3, seed=1)
        self.assertEqual(ext_w.features, "extended")
        paper_w, _ = foothold.train_weights(groups, folds=3, seed=1, features="paper")
        self.assertEqual(paper_w.weights.shape, (4, 11))
        with self.assertRaisesRegex(foothold.InputError, "stance_clearance"):
            foothold.train_weights(paper, features="extended")
        # Extended labels are scored by paper weights on their first 11 features.
        acc = foothold.pairwise_accuracy(groups, paper_w)
        self.assertEqual(acc, foothold.pairwise_accuracy(paper, paper_w))


class SelectionDetailsTest(unittest.TestCase):
    """Verdict names, the chosen candidate's values in the weights' set, robots by name, radii."""

    def riser_map(self):
        # A 10 cm riser across a 1 cm map at x = 1.095 (as SelectTest's leg check test).
        points = grid_points((0.505, 2.5), (0.505, 2.0), 0.01,
                             lambda x, y: np.where(x >= 1.095, 0.10, 0.0))
        return foothold.build_elevation_map(points, origin=(0.0, 0.0))[0]

    def test_every_verdict_code_is_named(self):
        self.assertEqual(foothold.VERDICT_NAMES,
                         ("candidate", "invalid", "curvature", "unreachable", "filled", "slope",
                          "height_spread"))
        # Codes 5 and 6 (slope, height spread) appear at the riser; every code that appears
        # has a name.
        result = foothold.select_footholds(self.riser_map(), "paper", (1.505, 1.435),
                                           heading_deg=0.0, check_legs=False)
        seen = set()
        for leg in foothold.LEGS:
            seen.update(int(v) for v in result[leg].verdicts)
        self.assertTrue({5, 6} & seen, seen)
        for code in seen:
            self.assertLess(code, len(foothold.VERDICT_NAMES))

    def test_chosen_values_recompute_the_chosen_cost(self):
        weights = foothold.CostWeights.preset("default")
        self.assertEqual(weights.features, "extended")
        result = foothold.select_footholds(self.riser_map(), weights, (1.505, 1.435),
                                           heading_deg=0.0)
        for leg in foothold.LEGS:
            s = result[leg]
            self.assertIsNotNone(s.chosen, leg)
            self.assertEqual(s.feature_set, "extended")
            self.assertEqual(s.chosen_values.shape, (len(weights.feature_names),))
            # cost is W^T xi of the chosen cell itself (Eq. 22; the circle average is `score`),
            # to rounding (the selection sums the products in another order).
            self.assertTrue(math.isclose(weights.cost(leg, s.chosen_values), s.cost,
                                         rel_tol=1e-14, abs_tol=1e-14), leg)
            # The 11 of Eq. 20 come first in the extended set.
            np.testing.assert_array_equal(s.chosen_values[:11], s.chosen_features)
        paper = foothold.select_footholds(self.riser_map(), "paper", (1.505, 1.435),
                                          heading_deg=0.0)["LB"]
        self.assertEqual(paper.feature_set, "paper")
        np.testing.assert_array_equal(paper.chosen_values, paper.chosen_features)

    def test_model_accepts_the_robot_names_of_the_cli(self):
        emap = self.riser_map()
        go1 = foothold.RobotModel.load("go1")
        by_name = foothold.select_footholds(emap, "paper", (1.505, 1.435), heading_deg=0.0,
                                            model="go1")
        by_model = foothold.select_footholds(emap, "paper", (1.505, 1.435), heading_deg=0.0,
                                             model=go1)
        np.testing.assert_array_equal(by_name.chosen, by_model.chosen)
        np.testing.assert_array_equal(foothold.default_footholds((1.5, 1.4), heading_deg=0.0,
                                                                 model="go1"),
                                      foothold.default_footholds((1.5, 1.4), heading_deg=0.0,
                                                                 model=go1))
        np.testing.assert_array_equal(
            foothold.foot_in_body("LF", [0, 50, -100], model="paper"),
            foothold.foot_in_body("LF", [0, 50, -100]))
        import pathlib
        urdf = pathlib.Path(go1.kinematics_source.split("'")[1])
        np.testing.assert_array_equal(
            foothold.foot_in_body("LF", [0, 50, -100], model=urdf),
            foothold.foot_in_body("LF", [0, 50, -100], model=go1))
        with self.assertRaisesRegex(foothold.InputError, "^model: expected a foothold.RobotModel"):
            foothold.foot_in_body("LF", [0, 50, -100], model=3)
        with self.assertRaisesRegex(foothold.InputError, "g01"):
            foothold.foot_in_body("LF", [0, 50, -100], model="g01")

    def test_radii_m_on_a_coarse_map(self):
        # A flat 4 cm map with one point per cell: the paper's 2 cm radius reaches no neighbour.
        emap = foothold.ElevationMap.from_heights(np.zeros((75, 75)), resolution_m=0.04)
        with self.assertWarnsRegex(UserWarning, "the 2 cm PCA radius reaches no neighbour of a "
                                   "4 cm cell.*--radii 0.04,0.1"):
            plain = foothold.select_footholds(emap, "paper", (1.5, 1.5), heading_deg=0.0)
        with self.assertWarnsRegex(UserWarning, "--radii 0.04,0.1"):
            foothold.select_footholds_checked(emap, "paper", (1.5, 1.5), heading_deg=0.0)
        for leg in foothold.LEGS:
            self.assertIsNone(plain[leg].chosen, leg)
            self.assertIn("too few points within the 2 cm radius on a 4 cm map: try --radii "
                          "0.04,0.1", plain[leg].no_choice_reason)
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # suited radii: no warning
            coarse = foothold.select_footholds(emap, "paper", (1.5, 1.5), heading_deg=0.0,
                                               radii_m=(0.04, 0.1))
        self.assertFalse(np.isnan(coarse.chosen).any())
        fm = foothold.compute_feature_map(emap, radii_m=(0.04, 0.1))
        with_map = foothold.select_footholds(emap, "paper", (1.5, 1.5), heading_deg=0.0,
                                             feature_map=fm, radii_m=(0.04, 0.1))
        np.testing.assert_array_equal(with_map.chosen, coarse.chosen)
        with self.assertRaisesRegex(foothold.InputError, "^radii_m: the feature_map"):
            foothold.select_footholds(emap, "paper", (1.5, 1.5), heading_deg=0.0,
                                      feature_map=fm, radii_m=(0.02, 0.05))
        with self.assertRaisesRegex(foothold.InputError, "^radii_m"):
            foothold.select_footholds(emap, "paper", (1.5, 1.5), heading_deg=0.0,
                                      radii_m=(-0.04, 0.1))


class HeightArrayMapTest(unittest.TestCase):
    """ElevationMap.from_heights: a map from a height grid in memory."""

    def heights(self):
        # 1 cm cells, 120 x 90 (x by y), a slope along x and a bump, a hole of unknown cells.
        j, i = np.mgrid[0:90, 0:120]
        z = 0.3 + 0.002 * i + 0.05 * np.exp(-((i - 60) ** 2 + (j - 30) ** 2) / 200.0)
        z[40:45, 70:80] = np.nan
        return z

    def test_round_trip_against_a_map_built_from_points(self):
        z = self.heights()
        origin = (-0.6, 2.0)
        emap = foothold.ElevationMap.from_heights(z, resolution_m=0.01, origin=origin)
        # The same map from one point at each known cell's centre.
        j, i = np.mgrid[0:z.shape[0], 0:z.shape[1]]
        known = ~np.isnan(z)
        points = np.column_stack([origin[0] + (i[known] + 0.5) * 0.01,
                                  origin[1] + (j[known] + 0.5) * 0.01, z[known]])
        built = foothold.build_elevation_map(points, resolution_m=0.01, origin=origin,
                                             fill_holes_m=0.0)[0]
        self.assertEqual((emap.geometry.cols, emap.geometry.rows), (120, 90))
        self.assertEqual((built.geometry.cols, built.geometry.rows), (120, 90))
        np.testing.assert_allclose(emap.elevation(), z, atol=1e-12)  # entry [j, i]: cell (i, j)
        np.testing.assert_allclose(emap.elevation(), built.elevation(), atol=1e-12)
        np.testing.assert_array_equal(emap.point_counts(), built.point_counts())
        self.assertAlmostEqual(emap.elevation_at((origin[0] + 0.105, origin[1] + 0.305)), z[30, 10],
                               places=12)
        np.testing.assert_allclose(foothold.compute_feature_map(emap).normals(),
                                   foothold.compute_feature_map(built).normals(), atol=1e-9)

    def test_variance_leaves_uncertain_cells_unknown(self):
        z = self.heights()
        variance = np.full(z.shape, 1e-4)
        variance[0:10, :] = 0.5
        emap = foothold.ElevationMap.from_heights(z, resolution_m=0.01, variance=variance,
                                                  max_variance_m2=0.01)
        self.assertTrue(np.isnan(emap.elevation()[0:10, :]).all())
        np.testing.assert_allclose(emap.elevation()[10:], z[10:], atol=1e-12)

    def test_bad_inputs_name_the_argument(self):
        z = self.heights()
        from_heights = foothold.ElevationMap.from_heights
        cases = [
            (dict(heights=np.zeros(5), resolution_m=0.01), "^heights: expected an array of shape"),
            (dict(heights=np.zeros((0, 4)), resolution_m=0.01), "^heights: the array has no entry"),
            (dict(heights=np.full((3, 3), np.nan), resolution_m=0.01), "^heights: every entry"),
            (dict(heights=np.array([[0.0, np.inf]]), resolution_m=0.01),
             r"^heights: entry \[0, 1\] is infinite"),
            (dict(heights=z, resolution_m=0.0), "^resolution_m"),
            (dict(heights=z, resolution_m=float("nan")), "^resolution_m"),
            (dict(heights=z, resolution_m=0.01, origin=(0.0, float("inf"))), "^origin"),
            (dict(heights=z, resolution_m=0.01, variance=np.zeros((2, 2)), max_variance_m2=1.0),
             "^variance: expected the shape of heights"),
            (dict(heights=z, resolution_m=0.01, variance=-np.ones(z.shape), max_variance_m2=1.0),
             r"^variance: entry \[0, 0\] must be a finite number >= 0"),
            (dict(heights=z, resolution_m=0.01, variance=np.zeros(z.shape)), "max_variance_m2"),
            (dict(heights=z, resolution_m=0.01, variance=np.zeros(z.shape), max_variance_m2=-1.0),
             "^max_variance_m2"),
        ]
        for kwargs, message in cases:
            heights = kwargs.pop("heights")
            with self.subTest(message=message):
                with self.assertRaisesRegex(foothold.InputError, message):
                    from_heights(heights, **kwargs)


class LiveMapTest(unittest.TestCase):
    """The live interface (docs/LIVE.md) on a synthetic floor and wall."""

    @staticmethod
    def frame(x):
        # Points of the floor z = 0 and of the wall x = 3 that a camera at (x, 0, 0.5) looking
        # along +x (optical z forward, x right, y down) sees, in the camera frame.
        pts = []
        for a in np.arange(x + 0.3, 3.0, 0.03):
            for b in np.arange(-1.0, 1.0, 0.03):
                pts.append((a, b, 0.0))
        for b in np.arange(-1.0, 1.0, 0.03):
            for z in np.arange(0.0, 1.0, 0.03):
                pts.append((3.0, b, z))
        w = np.array(pts) - np.array([x, 0.0, 0.5])
        return np.column_stack([-w[:, 1], -w[:, 2], w[:, 0]])

    def test_frames_and_odometry(self):
        x_b_c = np.eye(4)
        x_b_c[:3, :3] = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]
        live = foothold.LiveMap(x_b_c=x_b_c, grid_origin=(-1, -2), resolution=0.02,
                                cols=250, rows=200)
        with self.assertRaises(foothold.LiveMapError):
            live.pose
        with self.assertRaises(foothold.InputError):  # LiveMapError is an InputError
            live.add_odometry(0.0, np.eye(4), np.eye(6) * 1e-4)
        report = live.add_frame(0.0, self.frame(0.0), camera="test")
        self.assertEqual(report["index"], 0)
        self.assertFalse(report["registered"])
        step = np.eye(4)
        step[0, 3] = 0.105  # the odometry overstates a 10 cm step by 5 %
        for k in range(1, 6):
            live.add_odometry(0.1 * k, step, np.diag([1e-4, 1e-4, 1e-6, 1e-6, 1e-6, 1e-4]))
            report = live.add_frame(0.1 * k, self.frame(0.1 * k), camera="test")
            self.assertTrue(report["registered"])
            self.assertTrue(report["accepted"], report["reason"])
        # The wall fixes x: the belief is at the true 0.5 m, not the odometry's 0.525 m.
        self.assertAlmostEqual(live.pose[0, 3], 0.5, delta=0.005)
        self.assertEqual(live.covariance.shape, (6, 6))
        self.assertEqual(live.frames, 6)
        with self.assertRaises(foothold.LiveMapError):
            live.add_frame(0.2, self.frame(0.5), camera="test")  # time goes backwards
        with self.assertRaises(foothold.LiveMapError):
            live.add_frame(1.0, self.frame(0.5), camera="other")
        emap, sigma = live.map_seen_from(grid_origin=(0, -1), resolution=0.02, cols=100,
                                         rows=100)
        self.assertEqual(sigma.shape, (100, 100))
        self.assertTrue(np.all(sigma >= 0.0))


if __name__ == "__main__":
    unittest.main()
