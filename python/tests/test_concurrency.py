"""Threads change nothing: the same 1000-step rollout of a bundled kcbp scene is bit-identical with
1, 2 and 8 MjData in mujoco.rollout (one thread per MjData), with MuJoCo's own thread pool on one
MjData (mju_threadpool: 2 and 8 workers), in mujoco.batch (1, 2 and 8 threads, shared and persistent
MjData), and against a plain mj_step loop. np.array_equal on the
full physics state of every step, not allclose.

kcbp's collision callback reads only the model, the shared read-only BVH build and the geom poses
(plugin/README.md, "Build cache and threads"); a data race or any per-thread state would show up
here as a differing bit.
"""
import os

import mujoco
import numpy as np
import pytest
from mujoco import rollout

from kcbp._paths_runtime import models_dir

STEPS = 1000
STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS
# Scenes whose kcbp step is fast (ms per step on one core: ball_bowl 0.03, mug_hook 0.01,
# peg_in_hole 0.25, ball_torus 0.7) and the batch of perturbed starts rolled out for each.
SCENES = {"ball_bowl.xml": 8, "mug_hook.xml": 8, "peg_in_hole.xml": 8, "ball_torus.xml": 8}
THREADS = (1, 2, 8)


def load(scene):
    return mujoco.MjModel.from_xml_path(os.path.join(models_dir(), "scenes", scene))


def initial_states(m, nbatch):
    """nbatch full-physics states: the scene's start, its free bodies nudged by up to 1 mm."""
    d = mujoco.MjData(m)
    free = [m.jnt_qposadr[j] for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
    rng = np.random.default_rng(7)
    out = np.empty((nbatch, mujoco.mj_stateSize(m, STATE)))
    for b in range(nbatch):
        mujoco.mj_resetData(m, d)
        for a in free:
            d.qpos[a:a + 2] += rng.uniform(-1e-3, 1e-3, 2) if b else 0.0
        mujoco.mj_getState(m, d, out[b], STATE)
    return out


def plain_loop(m, d, state0, steps=STEPS):
    """mj_step from state0; returns (steps, nstate) states after every step and the largest ncon."""
    mujoco.mj_setState(m, d, state0, STATE)
    out = np.empty((steps, state0.size))
    ncon = 0
    for i in range(steps):
        mujoco.mj_step(m, d)
        mujoco.mj_getState(m, d, out[i], STATE)
        ncon = max(ncon, d.ncon)
    return out, ncon


@pytest.mark.parametrize("scene", list(SCENES))
def test_rollout_1_2_8_threads_bit_identical(scene, plugin_loaded):
    m = load(scene)
    x0 = initial_states(m, SCENES[scene])
    got = {}
    for n in THREADS:
        datas = [mujoco.MjData(m) for _ in range(n)]
        state, _ = rollout.rollout(m, datas, x0, nstep=STEPS)
        assert state.shape == (len(x0), STEPS, x0.shape[1])
        got[n] = state
    # The rollouts are real: bodies moved and touched kcbp geoms (checked on the plain loop).
    ref, ncon = plain_loop(m, mujoco.MjData(m), x0[0])
    assert ncon > 0, f"{scene}: no contact in {STEPS} steps, the test would prove nothing"
    assert not np.array_equal(ref[-1], x0[0])
    assert np.isfinite(got[1]).all()
    assert np.array_equal(got[1][0], ref), f"{scene}: rollout differs from mj_step"
    for n in THREADS[1:]:
        diff = np.argwhere(got[n] != got[1])
        assert np.array_equal(got[n], got[1]), f"{scene}: {n} threads differ from 1 first at (batch, step, index) {diff[0]}"
    # The perturbed starts give different trajectories (the batches are not trivially equal).
    assert not np.array_equal(got[1][0], got[1][1])


@pytest.mark.parametrize("scene", ["bowl_stack.xml", "peg_in_hole.xml", "ball_torus.xml"])
def test_mju_threadpool_2_8_workers_bit_identical(scene, plugin_loaded):
    # bowl_stack has several kcbp pairs in contact at once: the pool's narrowphase has work to share.
    m = load(scene)
    x0 = initial_states(m, 1)[0]
    serial, ncon = plain_loop(m, mujoco.MjData(m), x0)
    assert ncon > 0
    for n in (2, 8):
        d = mujoco.MjData(m)
        mujoco.mju_threadpool(d, n)
        pooled, _ = plain_loop(m, d, x0)
        diff = np.argwhere(pooled != serial)
        assert np.array_equal(pooled, serial), f"{scene}: thread pool of {n} differs first at (step, index) {diff[0]}"


@pytest.mark.parametrize("scene", ["ball_torus.xml", "peg_in_hole.xml"])
def test_mujoco_batch_bit_identical_to_plain_loops(scene, plugin_loaded):
    """mujoco.batch steps each simulation from its state row on a shared MjData per thread (or one
    per simulation, persistent): kcbp's contact memory travels in plugin_state, inside the row, and
    its per-thread coherence cache only skips proven work, so every simulation ends bit for bit as
    its own mj_step loop, at 1, 2 and 8 threads."""
    from mujoco import batch as mjbatch

    m = load(scene)
    nsim, steps = 4, 300
    x0 = initial_states(m, nsim)
    d = mujoco.MjData(m)
    refs = []
    for i in range(nsim):
        states, ncon = plain_loop(m, mujoco.MjData(m), x0[i], steps)
        assert ncon > 0, f"{scene}: no contact in {steps} steps, the test would prove nothing"
        refs.append(states[-1])
    assert not np.array_equal(refs[0], refs[1])
    rows = mujoco.mjtState.mjSTATE_INTEGRATION
    for nthread, persistent in ((1, False), (2, False), (8, False), (2, True)):
        b = mjbatch.Batch(m, nsim, nthread, persistent)
        for i in range(nsim):
            mujoco.mj_resetData(m, d)
            mujoco.mj_setState(m, d, x0[i], STATE)
            mujoco.mj_getState(m, d, b.state[i], rows)
        b.step(nstep=steps)
        for i in range(nsim):
            mujoco.mj_setState(m, d, b.state[i], rows)
            got = np.empty_like(refs[i])
            mujoco.mj_getState(m, d, got, STATE)
            assert np.array_equal(got, refs[i]), f"{scene}: batch of {nthread} threads (persistent {persistent}) differs for simulation {i}"
