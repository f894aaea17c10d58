import gc

import numpy as np
import pytest

import kcbp


def test_polytope_bounds_every_point(cube_points):
    p = kcbp.build(cube_points, k=26)
    assert p.k == 26 and p.normals.shape == (26, 3) and p.offsets.shape == (26,)
    assert np.all(cube_points @ p.normals.T <= p.offsets + 1e-12)
    np.testing.assert_allclose(np.linalg.norm(p.normals, axis=1), 1.0, atol=1e-12)


def test_offsets_are_attained_by_support_index(cube_points):
    p = kcbp.build(cube_points, k=14)
    s, n = cube_points[p.support_index], p.normals
    attained = (n[:, 0] * s[:, 0] + n[:, 1] * s[:, 1]) + n[:, 2] * s[:, 2]  # the core's evaluation order, exact
    np.testing.assert_array_equal(attained, p.offsets)


def test_cube_hull_is_recovered_exactly(cube_points):
    # The 6 largest hull faces are kept as normals, so the cube is its own k-CBP: tau = 1, volume 8.
    p = kcbp.build(cube_points, k=26)
    assert p.volume == pytest.approx(8.0, rel=1e-9)
    assert p.tightness == pytest.approx(1.0, rel=1e-9)


def test_faces_index_vertices_on_their_plane(cube_points):
    p = kcbp.build(np.random.default_rng(1).normal(size=(2000, 3)), k=20)
    assert len(p.faces) == len(p.face_planes) > 0
    for face, plane in zip(p.faces, p.face_planes):
        np.testing.assert_allclose(p.vertices[face] @ p.normals[plane], p.offsets[plane], atol=1e-9)


def test_kcbp_is_at_least_as_tight_as_the_kdop():
    pts = np.random.default_rng(2).normal(size=(5000, 3)) * [1.0, 0.5, 0.2]
    kc, dop = kcbp.build(pts, k=26), kcbp.build_kdop(pts, k=26)
    assert dop.method == "kdop" and 0 < dop.tightness <= kc.tightness <= 1.0


def test_arrays_are_read_only_views_that_outlive_the_polytope(cube_points):
    p = kcbp.build(cube_points)
    normals, faces, expected = p.normals, p.faces, p.normals.copy()
    assert not normals.flags.writeable
    with pytest.raises(ValueError):
        normals[0, 0] = 2.0
    del p
    gc.collect()
    np.testing.assert_array_equal(normals, expected)
    assert faces[0].dtype == np.uint32 and len(faces[0]) >= 3


def test_float32_and_fortran_inputs_convert(cube_points):
    a = kcbp.build(cube_points.astype(np.float32), k=14)
    b = kcbp.build(np.asfortranarray(cube_points), k=14)
    assert a.k == b.k == 14
    np.testing.assert_array_equal(b.offsets, kcbp.build(cube_points, k=14).offsets)


@pytest.mark.parametrize("bad", [np.zeros((10, 2)), np.zeros(30), np.zeros((10, 3, 1)), [[0.0, 0.0, 0.0]] * 10, "points"])
def test_wrong_shapes_and_types_raise_type_error(bad):
    with pytest.raises(TypeError, match="incompatible function arguments"):
        kcbp.build(bad)


@pytest.mark.parametrize("kwargs, message", [({"k": 3}, "k must be"), ({"k": 2000}, "k must be"), ({"grid": 0}, "grid"),
                                             ({"backend": "nope"}, "unknown backend"), ({"backend": "gl-compute"}, "gl")])
def test_bad_options_raise_value_error(cube_points, kwargs, message):
    with pytest.raises(ValueError, match=message):
        kcbp.build(cube_points, **kwargs)


@pytest.mark.parametrize("pts, message", [(np.full((10, 3), np.nan), "not finite"), (np.zeros((0, 3)), "points"),
                                          (np.zeros((10, 3)), "points"), (np.c_[np.arange(10.0), np.zeros((10, 2))], "points")])
def test_point_sets_without_volume_raise_value_error(pts, message):
    with pytest.raises(ValueError, match=message):
        kcbp.build(pts)


def test_exact_hull_of_a_cube():
    v, f, vol = kcbp.exact_hull(np.array([[x, y, z] for x in (0, 2) for y in (0, 2) for z in (0, 2)], float))
    assert len(v) == 8 and f.shape == (12, 3) and vol == pytest.approx(8.0)


def test_read_mesh_reports_a_missing_file():
    with pytest.raises(ValueError, match="no_such_file.stl"):
        kcbp.read_mesh("no_such_file.stl")
