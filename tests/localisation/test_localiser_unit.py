"""The localisation service on the 2-D test double (fast, no simulator): the gyro's heading
replaces the wheels' in the motion model, a global localisation converges in a two-room flat,
and a kidnapping is noticed from the scans alone."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robots.hal import Pose2D
from robots.localisation import Localiser, MonteCarloLocalizer
from robots.localisation.service import LOCALISING, TRACKING
from skills.navigation.mapping import LogOddsMapper


def _fakeworld():
    import importlib.util
    import sys
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "navigation" / "fakeworld.py"
    spec = importlib.util.spec_from_file_location("nav_fakeworld", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["nav_fakeworld"] = mod
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    return mod


_fw = _fakeworld()
FakeWorld, two_rooms = _fw.FakeWorld, _fw.two_rooms


@pytest.fixture(scope="module")
def flat_map():
    """The two-room flat mapped from a few known poses (as test_mapping_mcl's map)."""
    world = FakeWorld(two_rooms(), 0.02, (1.0, 1.0, 0.0), seed=1)
    m = LogOddsMapper(0, 0, 6, 4, 0.05)
    for x, y in [(1, 1), (2, 1.5), (1, 2.2), (2.5, 3), (4, 2), (5, 3), (4.2, 1.2), (5.5, 1.5), (3, 2)]:
        for yaw in (0.0, 2.1, 4.2):
            world.base.truth[:] = (x, y, yaw)
            s = world.robot.lidar.scan()
            m.integrate(s.ranges, s.angles, (x + 0.17 * math.cos(yaw), y + 0.17 * math.sin(yaw), yaw))
    return m.grid()


def test_gyro_heading_replaces_the_wheels(flat_map):
    """Wheels claim a quarter turn, the gyro says none: with the gyro the cloud keeps its heading."""
    for gyro, expected in ((None, math.pi / 2), (0.0, 0.0)):
        mcl = MonteCarloLocalizer(flat_map, seed=0)
        mcl.initialise((1.5, 1.2, 0.0), 0.01, 0.01)
        mcl.predict((0.0, 0.0, 0.0))
        mcl.predict((0.0, 0.0, math.pi / 2), yaw_increment=gyro)
        assert abs(mcl.estimate().yaw - expected) < 0.05


def test_global_localisation_converges_while_turning(flat_map):
    world = FakeWorld(two_rooms(), 0.02, (4.2, 2.9, 1.0), seed=5, localiser_map=flat_map)
    loc = world.base.localiser
    loc.global_localisation()
    assert loc.status.state == LOCALISING
    for _ in range(150):
        if loc.status.state == TRACKING:
            break
        world.base.command_velocity(0.0, 0.0, 0.6)
        world.step(0.1)
    e, t = loc.pose, world.base.truth
    assert loc.status.state == TRACKING
    assert math.hypot(e.x - t[0], e.y - t[1]) < 0.1 and abs((e.yaw - t[2] + math.pi) % (2 * math.pi) - math.pi) < 0.1


def test_a_kidnapping_is_noticed_from_the_scans(flat_map):
    world = FakeWorld(two_rooms(), 0.02, (1.2, 1.0, 0.0), seed=2, localiser_map=flat_map)
    loc = world.base.localiser
    for _ in range(5):
        world.step(0.1)
    assert loc.status.state == TRACKING and loc.status.consistency > 0.8
    world.base.truth[:] = (4.5, 3.0, 2.0)  # carried into the other room; the wheels saw nothing
    for _ in range(30):
        world.step(0.1)
        if loc.relocalisations:
            break
    assert loc.relocalisations == 1


def test_without_a_map_it_dead_reckons():
    loc = Localiser(None, (0.17, 0.0, 0.0), odometry=Pose2D(10.0, 0.0, 0.0))
    loc.set_initial_pose(Pose2D(1.0, 2.0, math.pi / 2))
    loc.step(0.1, Pose2D(11.0, 0.0, 0.0), scan=lambda: pytest.fail("no map: no scan needed"))
    assert np.allclose([loc.pose.x, loc.pose.y, loc.pose.yaw], [1.0, 3.0, math.pi / 2])
    assert loc.status.state == "dead_reckoning" and loc.status.ok


def test_unmapped_space_is_no_evidence_against_the_estimate(flat_map):
    """Beams into space the map never saw (here: the whole east room) count neither way, so a
    robot at its true pose looking through the doorway stays consistent; seen from a wrong pose
    the same scan's rays cross mapped walls and end in free space, and the measure collapses."""
    from robots.localisation.grid import OccupancyGrid

    data = flat_map.data.copy()
    _, c = flat_map.world_to_cell(3.2, 0.0)
    data[:, c:] = -1  # the builder never entered the east room
    half = OccupancyGrid(data, flat_map.resolution, flat_map.origin)
    world = FakeWorld(two_rooms(), 0.02, (2.0, 2.0, 0.0), seed=3, localiser_map=half)
    s = world.robot.lidar.scan()
    mcl = MonteCarloLocalizer(half, seed=0)
    offset = world.base.localiser.offset
    assert mcl.consistency(s.ranges, s.angles, offset, (2.0, 2.0, 0.0)) > 0.9
    # the same beams judged the old way (end point near a mapped obstacle, else not explained)
    bx, by = mcl._beams(s.ranges, s.angles, offset, mcl.beams)
    row, col, inside = mcl._cells(np.array([(2.0, 2.0, 0.0)]), bx, by)
    d = np.where(inside[0], mcl.distance[np.clip(row[0], 0, data.shape[0] - 1), np.clip(col[0], 0, data.shape[1] - 1)], np.inf)
    assert np.mean(d <= mcl.inlier_dist) < 0.8, "the scan should look into the unmapped room"
    for wrong in ((1.0, 1.0, 0.0), (2.0, 3.0, 0.5), (1.5, 2.0, 1.2)):
        assert mcl.consistency(s.ranges, s.angles, offset, wrong) < 0.55, wrong


def test_refinement_at_rest_finds_the_maximum_of_the_scans_likelihood(flat_map):
    """Started 2 cm and 1 degree off, the refinement moves the cloud onto the pose where the
    likelihood field of the scans taken at rest peaks (checked on a 2 mm grid around it); a fit
    farther than the allowed shift is refused and leaves the cloud where it was."""
    truth = (2.0, 1.6, 0.4)
    world = FakeWorld(two_rooms(), 0.02, truth, seed=4, localiser_map=flat_map)
    offset = world.base.localiser.offset
    scans = []
    for _ in range(3):
        s = world.robot.lidar.scan()
        scans.append((s.ranges, s.angles))
    mcl = MonteCarloLocalizer(flat_map, seed=0)
    mcl.initialise((truth[0] + 0.02, truth[1] - 0.015, truth[2] + math.radians(1.0)), 0.005, 0.005)
    before = mcl.estimate()
    got = mcl.refine(scans, offset)
    assert got is not None
    after = mcl.estimate()
    assert math.isclose(after.x - before.x, got[0] - before.x, abs_tol=1e-9)  # the cloud moved with it
    bx = np.concatenate([mcl._beams(r, a, offset, 360)[0] for r, a in scans])
    by = np.concatenate([mcl._beams(r, a, offset, 360)[1] for r, a in scans])
    d = np.arange(-0.01, 0.0101, 0.002)
    X, Y = np.meshgrid(d, d)
    grid = np.column_stack([got[0] + X.ravel(), got[1] + Y.ravel(), np.full(X.size, got[2])])
    field = mcl._field(grid, bx, by, True).sum(axis=1)
    at = mcl._field(np.array([got]), bx, by, True).sum()
    assert at >= field.max() - 1e-6 * abs(at)
    # a start the search would have to leave by more than max_shift: refused, cloud unchanged
    mcl.initialise((truth[0] + 0.03, truth[1], truth[2]), 0.002, 0.002)
    far = mcl.estimate()
    assert mcl.refine(scans, offset, max_shift=0.005) is None
    assert mcl.estimate().x == far.x
