import threading
import time

import numpy as np
import pytest

import kcbp
from kcbp.suites import scene_shape
from conftest import box_mesh


@pytest.fixture(scope="module")
def cube():
    v, f = box_mesh(0.5)  # unit cube centred at the origin
    return kcbp.Mesh(v, f, k=14, leaf=2, name="cube")


def test_mesh_keeps_its_geometry_and_stats(cube):
    assert cube.name == "cube" and cube.k == 14 and cube.faces.shape == (12, 3) and cube.vertices.shape == (8, 3)
    assert cube.stats["nodes"] >= cube.stats["leaves"] >= 6  # 12 triangles, 2 per leaf
    assert cube.length_scale == pytest.approx(3 ** 0.5)


def test_an_inside_out_mesh_is_turned_back_and_collides_as_the_mesh(cube):
    v, f = box_mesh(0.5)
    turned = kcbp.Mesh(v, f[:, [0, 2, 1]], k=14, leaf=2, name="inside-out cube")
    assert cube.stats["turned_faces"] == 0 and not cube.stats["inside_out"]
    assert turned.stats["turned_faces"] == 12 and turned.stats["inside_out"]
    np.testing.assert_array_equal(turned.faces, cube.faces)
    pose = ([0.9, 0.05, 0], [1, 0, 0, 0])
    a, b = kcbp.collide(cube, None, cube, pose), kcbp.collide(turned, None, turned, pose)
    assert len(a) >= 1
    np.testing.assert_array_equal(a.dist, b.dist)
    np.testing.assert_array_equal(a.normal, b.normal)


# Found by this test and the harness: face-on-face overlaps gave dist 0 (no vertex strictly inside;
# the coplanar side faces reported a point outside their overlap). Fixed in triangle_tests.cc
# (coplanar crossing point) and mesh_contacts.cc (lens thickness and mid-lens position).
def test_overlapping_cubes_give_the_exact_depth_and_normal(cube):
    c = kcbp.collide(cube, None, cube, ([0.9, 0, 0], [1, 0, 0, 0]))
    assert 1 <= len(c) <= 4 and c.intersect
    np.testing.assert_allclose(c.dist, -0.1, atol=1e-9)
    np.testing.assert_allclose(c.normal, np.tile([1.0, 0, 0], (len(c), 1)), atol=1e-9)
    assert np.all(np.abs(c.pos[:, 0] - 0.45) < 1e-9)


def test_penetration_contacts_name_the_vertex_whose_depth_they_measure(cube):
    # A small cube sunk 0.01 into the unit cube's top: its four bottom corners are inside.
    v, f = box_mesh(0.2)
    small = kcbp.Mesh(v, f, k=14, leaf=2, name="small cube")
    c = kcbp.collide(cube, None, small, ([0.1, 0.05, 0.5 + 0.2 - 0.01], [1, 0, 0, 0]))
    assert len(c) == 4 and c.intersect
    assert np.all(c.vert_a == -1)  # none of the unit cube's corners is inside the small one
    np.testing.assert_allclose(small.vertices[c.vert_b][:, 2], -0.2, atol=1e-12)  # its bottom corners
    assert len(set(c.vert_b.tolist())) == 4
    np.testing.assert_allclose(c.dist, -0.01, atol=1e-9)
    sphere = kcbp.collide(cube, None, kcbp.Primitive("sphere", [0.25]), (np.array([0, 0, 0.7]), np.eye(3)))
    assert sphere.vert_a.tolist() == [-1] and sphere.vert_b.tolist() == [-1]


def test_separated_cubes_give_no_contact_and_a_margin_finds_them(cube):
    far = ([1.2, 0, 0], [1, 0, 0, 0])
    assert len(kcbp.collide(cube, None, cube, far)) == 0
    c = kcbp.collide(cube, None, cube, far, margin=0.3)
    assert len(c) >= 1 and c.dist.min() == pytest.approx(0.2, abs=1e-9)


def test_cube_against_a_sphere_primitive(cube):
    c = kcbp.collide(cube, None, kcbp.Primitive("sphere", [0.25]), (np.array([0, 0, 0.7]), np.eye(3)))
    assert len(c) == 1 and c.tri_b[0] == -1 and 0 <= c.tri_a[0] < 12
    assert c.dist[0] == pytest.approx(-0.05, abs=1e-9)
    np.testing.assert_allclose(c.normal[0], [0, 0, 1], atol=1e-9)


def test_max_contacts_caps_the_answer(cube):
    c = kcbp.collide(cube, None, cube, ([0.9, 0.1, 0.05], [1, 0, 0, 0]), max_contacts=1)
    assert len(c) == 1


def test_four_by_four_pose_and_quaternion_agree(cube):
    q = np.array([np.cos(0.3), 0, 0, np.sin(0.3)])  # 0.6 rad about z
    m = np.eye(4)
    m[:3, :3] = [[np.cos(0.6), -np.sin(0.6), 0], [np.sin(0.6), np.cos(0.6), 0], [0, 0, 1]]
    m[:3, 3] = [0.95, 0.1, 0]
    a = kcbp.collide(cube, None, cube, ([0.95, 0.1, 0], q))
    b = kcbp.collide(cube, None, cube, m)
    np.testing.assert_allclose(a.dist, b.dist, atol=1e-12)


@pytest.mark.parametrize("pose, err", [(([0, 0, 0], np.ones((3, 3))), ValueError), (([0, 0], [1, 0, 0, 0]), ValueError),
                                       (([0, 0, 0], [0, 0, 0, 0]), ValueError), ("pose", TypeError),
                                       (([np.nan, 0, 0], [1, 0, 0, 0]), ValueError)])
def test_bad_poses_raise(cube, pose, err):
    with pytest.raises(err):
        kcbp.collide(cube, None, cube, pose)


def test_collide_refuses_what_is_not_a_shape(cube):
    with pytest.raises((TypeError, ValueError)):
        kcbp.collide(cube, None, None, None)
    with pytest.raises(ValueError, match="max_contacts"):
        kcbp.collide(cube, None, cube, None, max_contacts=0)


@pytest.mark.parametrize("faces, err, message", [
    (np.array([[0, 1, 8]]), ValueError, "outside"), (np.array([[0, 1, -1]]), ValueError, "outside"),
    (np.array([[0.0, 1.0, 2.0]]), TypeError, "integer"), (np.zeros((0, 3), int), ValueError, "no triangles"),
    (np.array([[0, 1]]), TypeError, "incompatible")])
def test_bad_faces_raise(faces, err, message):
    v, _ = box_mesh(0.5)
    with pytest.raises(err, match=message):
        kcbp.Mesh(v, faces)


@pytest.mark.parametrize("kwargs", [{"k": 2}, {"leaf": 0}, {"leaf": 65}, {"normals": "other"}])
def test_bad_mesh_options_raise_value_error(kwargs):
    v, f = box_mesh(0.5)
    with pytest.raises(ValueError):
        kcbp.Mesh(v, f, **kwargs)


@pytest.mark.parametrize("args", [("cone", [1.0]), ("sphere", [-1.0]), ("capsule", [0.1]), ("box", [])])
def test_bad_primitives_raise_value_error(args):
    with pytest.raises(ValueError):
        kcbp.Primitive(*args)


def test_mesh_arrays_outlive_the_mesh():
    v, f = box_mesh(0.5)
    m = kcbp.Mesh(v, f)
    verts = m.vertices
    del m
    np.testing.assert_array_equal(verts, v)


def test_long_calls_release_the_gil():
    # While a build of 2M points runs on a worker thread, this thread must keep running Python.
    pts = np.random.default_rng(0).normal(size=(2_000_000, 3))
    done = threading.Event()
    worker = threading.Thread(target=lambda: (kcbp.build(pts, k=64, refine_iterations=0), done.set()))
    ticks = 0
    worker.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    assert ticks >= 10


def _ring_and_ball():
    """The ball_torus scene's torus (major radius 0.1, tube 0.04) and ball (r 0.08) as kcbp meshes,
    and how far along the torus's axis, x in its geom frame (MuJoCo aligns a mesh with its
    principal axes), the ball seats in the ring."""
    torus, ball = (scene_shape("ball_torus.xml", g) for g in ("torus", "ball"))
    return kcbp.Mesh(torus.vertices, torus.faces), kcbp.Mesh(ball.vertices, ball.faces), np.sqrt(0.12 ** 2 - 0.1 ** 2)


def test_a_cache_gives_the_plain_answers_along_a_trajectory():
    ring, ball, seat = _ring_and_ball()
    cache = kcbp.Cache()
    rng = np.random.default_rng(2)
    from_cache = 0
    # Resting slightly sunk in the ring, then lifted clear of it (the certificate of a pair apart).
    for i, z in enumerate(np.concatenate([np.full(60, seat - 0.0005), np.full(60, seat + 0.002)])):
        pose_b = (np.array([z, 0, 0]) + 1e-7 * rng.standard_normal(3), [1, 1e-6 * i, 0, 0])
        plain = kcbp.collide(ring, None, ball, pose_b, max_contacts=8, pairs=True)
        cached = kcbp.collide(ring, None, ball, pose_b, max_contacts=8, pairs=True, cache=cache)
        assert plain.intersect == cached.intersect == (i < 60)
        for name in ("pos", "normal", "dist", "tri_a", "tri_b", "pairs"):
            np.testing.assert_array_equal(getattr(plain, name), getattr(cached, name), err_msg=f"step {i}: {name}")
        from_cache += cached.stats["from_cache"]
        assert not plain.stats["from_cache"]
    assert from_cache > 100, from_cache
    # Another pair with the same cache starts over, and still answers as the plain query does.
    sphere = kcbp.Primitive("sphere", [0.08])
    for x in (seat - 0.0005, seat - 0.0005):
        plain = kcbp.collide(ring, None, sphere, ([x, 0, 0], [1, 0, 0, 0]))
        cached = kcbp.collide(ring, None, sphere, ([x, 0, 0], [1, 0, 0, 0]), cache=cache)
        assert len(plain) > 0
        np.testing.assert_array_equal(plain.dist, cached.dist)
    with pytest.raises(TypeError, match="cache must be a kcbp.Cache"):
        kcbp.collide(ring, None, ball, None, cache="yes")


def test_persistence_carries_a_slow_pairs_contacts_and_queries_beyond_the_tolerance():
    """With persist, the ring's 4 contacts are carried while the ball creeps (each vertex's ray depth
    changed by the motion across the face the ray exits, d.m / n.m), and queried afresh once it has
    crept farther than the tolerance."""
    ring, ball, seat = _ring_and_ball()
    shapes = [scene_shape("ball_torus.xml", g) for g in ("torus", "ball")]

    def face_normal(shape, t):
        a, b, c = shape.vertices[shape.faces[t]]
        n = np.cross(b - a, c - a)
        return n / np.linalg.norm(n)

    memory = kcbp.ContactMemory()
    at = lambda x: ([seat - 0.0003 + x, 0.0003, 0], [1, 0, 0, 0])
    found = kcbp.collide(ring, None, ball, at(0), memory=memory, persist=3e-5)
    assert len(found) == 4 and not found.stats["from_memory"]
    step = 5e-8  # well under a tenth of the tolerance (3e-5 of the ball's box diagonal, 8e-6 here)
    carried = kcbp.collide(ring, None, ball, at(step), memory=memory, persist=3e-5)
    assert carried.stats["from_memory"]
    exits = np.array([face_normal(shapes[0], ta) if vb >= 0 else face_normal(shapes[1], tb)
                      for ta, tb, vb in zip(found.tri_a, found.tri_b, found.vert_b)])
    assert np.all((found.vert_a >= 0) != (found.vert_b >= 0)), "each contact measures a vertex"
    np.testing.assert_allclose(carried.dist, found.dist + step * exits[:, 0] / np.sum(found.normal * exits, axis=1), rtol=0, atol=1e-15)
    fresh = kcbp.collide(ring, None, ball, at(step))
    assert abs(carried.dist[0] - fresh.dist[0]) < 1e-6
    sources = [kcbp.collide(ring, None, ball, at(i * step), memory=memory, persist=3e-5).stats["from_memory"] for i in range(2, 400)]
    assert sum(sources) > 300 and not all(sources), "carried, then queried once the tolerance is used up"
    assert not kcbp.collide(ring, None, ball, at(400 * step), memory=memory).stats["from_memory"]  # persist 0: queried
    with pytest.raises(ValueError, match="persist must be finite and >= 0"):
        kcbp.collide(ring, None, ball, at(0), memory=memory, persist=-1)
    with pytest.raises(ValueError, match="persist must be a number"):
        kcbp.collide(ring, None, ball, at(0), memory=memory, persist="lots")


def test_tracking_measures_the_remembered_vertices_while_the_pairs_stay():
    """With track, a ball creeping on the ring keeps its contact vertices, measured again (as deep as
    a fresh query finds them, to within the creep), while its intersecting pairs stay those of the
    query that generated them; other pairs generate afresh."""
    ring, ball, seat = _ring_and_ball()
    memory = kcbp.ContactMemory()
    at = lambda x: ([seat - 0.0003 + x, 0.0003, 0], [1, 0, 0, 0])
    first = kcbp.collide(ring, None, ball, at(0), memory=memory, track=2e-4)
    assert len(first) == 4 and not first.stats["tracked"]
    pairs0 = kcbp.collide(ring, None, ball, at(0), pairs=True).pairs
    tracked = 0
    for i in range(1, 30):
        x = i * 2e-8
        r = kcbp.collide(ring, None, ball, at(x), memory=memory, track=2e-4)
        same = np.array_equal(kcbp.collide(ring, None, ball, at(x), pairs=True).pairs, pairs0)
        assert r.stats["tracked"] == same
        if not same:
            break
        tracked += 1
        assert sorted(r.vert_a.tolist()) == sorted(first.vert_a.tolist()) and sorted(r.vert_b.tolist()) == sorted(first.vert_b.tolist())
        assert abs(r.dist[0] - kcbp.collide(ring, None, ball, at(x)).dist[0]) < 2 * x
    assert tracked >= 5
    moved = kcbp.collide(ring, None, ball, at(3e-4), memory=memory, track=2e-4)
    assert not moved.stats["tracked"] and len(moved) > 0
    with pytest.raises(ValueError, match="track must be finite and >= 0"):
        kcbp.collide(ring, None, ball, at(0), memory=memory, track=float("nan"))


def test_a_cache_certifies_pairs_that_stay_intersecting_and_answers_as_the_plain_query():
    """A ball creeping on the ring, queried from a kcbp.Cache with memory and tracking: most of its
    intersecting pairs come from their certificates (stats["certified"]) without an exact test,
    and every answer is bit for bit the plain query's with the same memory (tracking gives no pairs:
    the contacts are compared)."""
    ring, ball, seat = _ring_and_ball()
    cache, memory, plain_memory = kcbp.Cache(), kcbp.ContactMemory(), kcbp.ContactMemory()
    at = lambda x: ([seat - 0.0003 + x, 0.0003, 0], [1, 0, 0, 0])
    certified = tracked = 0
    for i in range(60):
        x = i * 1e-7
        r = kcbp.collide(ring, None, ball, at(x), cache=cache, memory=memory, track=2e-4)
        p = kcbp.collide(ring, None, ball, at(x), memory=plain_memory, track=2e-4)
        assert p.stats["certified"] == 0 and r.stats["tracked"] == p.stats["tracked"]
        certified += r.stats["certified"]
        tracked += r.stats["tracked"]
        for field in ("pos", "normal", "dist"):
            np.testing.assert_array_equal(getattr(r, field), getattr(p, field))
    n_pairs = len(kcbp.collide(ring, None, ball, at(0), pairs=True).pairs)
    assert tracked > 30 and certified > 0.5 * n_pairs * tracked


def test_collide_plane_gives_the_vertices_below_a_plane_and_a_memory_keeps_them(cube):
    """The cube 0.01 below the plane z = 0 (its bottom face's four corners), a tilted plane, apart,
    and a ContactMemory that keeps the set along a jitter."""
    c = kcbp.collide_plane(cube, ([0, 0, 0.49], [1, 0, 0, 0]), None)
    assert len(c) == 4 and c.intersect
    np.testing.assert_allclose(c.dist, -0.01, atol=1e-12)
    np.testing.assert_allclose(c.normal, [[0, 0, -1]] * 4, atol=1e-12)
    np.testing.assert_allclose(c.pos[:, 2], -0.005, atol=1e-12)
    a = np.radians(30)
    tilted = ([0, 0, 0], [np.cos(a / 2), np.sin(a / 2), 0, 0])
    t = kcbp.collide_plane(cube, None, tilted)
    assert t.dist[0] == pytest.approx(-0.5 * (np.cos(a) + np.sin(a)), abs=1e-12)
    assert len(kcbp.collide_plane(cube, ([0, 0, 0.6], [1, 0, 0, 0]), None)) == 0
    assert len(kcbp.collide_plane(cube, ([0, 0, 0.6], [1, 0, 0, 0]), None, margin=0.2)) == 4
    memory = kcbp.ContactMemory()
    first = kcbp.collide_plane(cube, ([0, 0, 0.49], [1, 0, 0, 0]), None, memory=memory)
    assert memory.count == 4
    again = kcbp.collide_plane(cube, ([1e-9, 0, 0.49], [1, 0, 0, 0]), None, memory=memory, persist=3e-5)
    assert again.stats["from_memory"] and _same_set(first, again)
    with pytest.raises(ValueError, match="max_contacts"):
        kcbp.collide_plane(cube, None, None, max_contacts=0)


def _same_set(x, y, tol=1e-4):
    return len(x) == len(y) and all(np.min(np.linalg.norm(y.pos - p, axis=1)) < tol for p in x.pos)


def test_a_contact_memory_keeps_a_resting_ring_set_and_gives_way_to_depth():
    """The scene's ball seated 0.5 mm deep on the torus ring, jittered by micrometres and
    microradians at every query as a resting body is: re-chosen each query its 4 contacts change
    (the ring's candidates are nearly equally deep), with a ContactMemory they stay. (Seated 0.3 mm
    deep and 0.3 mm off the axis, the pose this test used before patch normals followed the overlap
    volume's gradient, the plain set no longer changes.)"""
    ring, ball, seat = _ring_and_ball()
    rng = np.random.default_rng(4)
    memory = kcbp.ContactMemory()
    assert memory.count == 0 and "0 contacts" in repr(memory)
    changes_plain = changes_memory = 0
    prev_plain = prev_memory = None
    for i in range(60):
        a = 2e-6 * rng.standard_normal()
        pose_b = (np.array([seat - 0.0005, 0, 0]) + 1e-7 * rng.standard_normal(3), [np.cos(a), 0, np.sin(a), 0])
        plain = kcbp.collide(ring, None, ball, pose_b)
        kept = kcbp.collide(ring, None, ball, pose_b, memory=memory)
        assert len(plain) == len(kept) == 4 and memory.count == 4
        assert kept.dist.min() <= 0.8 * plain.dist.min() < 0  # never shallower than the deepest allows
        if i:
            changes_plain += not _same_set(plain, prev_plain)
            changes_memory += not _same_set(kept, prev_memory)
        prev_plain, prev_memory = plain, kept
    assert changes_plain > 5, "without memory the ring's set changes (the case the memory is for)"
    assert changes_memory == 0
    # Pushed 2 mm sideways, one side of the ring much deeper: the kept set still holds a contact
    # within 0.8 of the deepest depth. Moved 8 mm, farther than a remembered contact may move
    # (1% of the ball's size), the answer is the plain one.
    pushed = ([seat - 0.0003, 0.002, 0], [1, 0, 0, 0])
    plain = kcbp.collide(ring, None, ball, pushed)
    kept = kcbp.collide(ring, None, ball, pushed, memory=memory)
    assert plain.dist[0] < 2 * prev_plain.dist.min() and kept.dist.min() <= 0.8 * plain.dist[0]
    far = ([seat - 0.0003, 0.008, 0], [1, 0, 0, 0])
    plain = kcbp.collide(ring, None, ball, far)
    kept = kcbp.collide(ring, None, ball, far, memory=memory)
    np.testing.assert_array_equal(plain.pos, kept.pos)
    np.testing.assert_array_equal(plain.dist, kept.dist)
    # Apart: nothing, and nothing remembered; clear() empties it too.
    assert len(kcbp.collide(ring, None, ball, ([seat + 0.01, 0, 0], [1, 0, 0, 0]), memory=memory)) == 0
    assert memory.count == 0
    kcbp.collide(ring, None, ball, far, memory=memory)
    assert memory.count > 0
    memory.clear()
    assert memory.count == 0
    with pytest.raises(TypeError, match="memory must be a kcbp.ContactMemory"):
        kcbp.collide(ring, None, ball, None, memory=kcbp.Cache())


def test_one_cache_shared_by_threads_stays_correct():
    ring, ball, seat = _ring_and_ball()
    seat -= 0.0005
    cache = kcbp.Cache()
    expected = kcbp.collide(ring, None, ball, ([seat, 0, 0], [1, 0, 0, 0])).dist
    assert len(expected) > 0
    errors = []

    def work():
        for _ in range(30):
            got = kcbp.collide(ring, None, ball, ([seat, 0, 0], [1, 0, 0, 0]), cache=cache).dist
            if not np.array_equal(got, expected):
                errors.append(got)

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors


def test_one_contact_seats_a_sphere_on_the_ring_along_its_axis():
    """With max_contacts=1 (MuJoCo's cap for a sphere against a mesh) the one contact clears the
    whole ring: up the torus's axis, about the axial sink over the contact's cosine, on the axis;
    the deepest point alone pointed along one tube radius, 56 degrees off the axis."""
    ring, _, seat = _ring_and_ball()
    sink = 0.001
    c = kcbp.collide(ring, None, kcbp.Primitive("sphere", [0.08]), ([seat - sink, 0, 0], [1, 0, 0, 0]), max_contacts=1)
    assert len(c) == 1
    assert c.normal[0][0] > np.cos(np.radians(1))
    assert np.hypot(c.pos[0][1], c.pos[0][2]) < 1e-3
    # Radial overlap over the cosine of the tube radius to the axis (0.0663 / 0.12): close to the
    # axial sink itself, less what the torus's 48 x 48 facets leave out.
    assert 0.5 * sink < -c.dist[0] < 1.2 * sink
