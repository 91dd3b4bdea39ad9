#!/usr/bin/env python3
"""MuJoCo 3 on a catchsim peer scene (catchsim bench-peers --scene): the same robot, ball, floor and
joint velocity commands, one physics step per command. Times the stepping alone, best and median of
--repeat runs from the initial state, and writes the result JSON that compare.py reads.

Usage: mujoco_peer.py SCENE_DIR [--repeat K] [--out RESULT.json]
"""
import argparse
import json
import os
import statistics
import time

import mujoco
import numpy as np
from mujoco import rollout

# Collision bits: the ball (BALL) collides with everything that has BALL in its conaffinity; the robot
# and the floor have contype 0, so neither collides with the other nor the robot with itself (as catchsim).
BALL = 2
# Contact stiffness candidates, in 1/dt^2 (MuJoCo's direct solref (-stiffness, -damping), accelerations
# per metre): the stiffest that reaches a pair's restitution is taken. At 1/dt^2 and above a 1 ms step
# cannot resolve the impact (the rebound depends on where in a step the ball arrives; 2/dt^2 gains energy).
STIFFNESS_FACTORS = (0.25, 0.125, 0.0625)
ARRIVAL_PHASES = 4


def rebound_model(scene):
    """The ball dropped on a plane without gravity: MuJoCo's restitution for a contact's solref."""
    ball, dt = scene["ball"], scene["dt"]
    s = mujoco.MjSpec()
    s.option.timestep = dt
    s.option.gravity = [0, 0, 0]
    s.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    s.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 1], contype=0, conaffinity=BALL, priority=1)
    add_ball(s, ball)
    m = s.compile()
    return m, mujoco.MjData(m)


def add_ball(spec, ball):
    r, mass = ball["radius"], ball["mass"]
    inertia = ball["inertia_factor"] * mass * r * r
    body = spec.worldbody.add_body(name="ball", mass=mass, inertia=[inertia] * 3, explicitinertial=True)
    body.add_freejoint(name="ball")
    body.add_geom(name="ball", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[r, 0, 0], density=0,
                  contype=BALL, conaffinity=0, priority=0)


def restitution(m, d, r, speed, solref):
    """Mean and spread over arrival phases within a step of the ball's rebound speed ratio."""
    m.geom_solref[0] = solref
    ratios = []
    for k in range(ARRIVAL_PHASES):
        mujoco.mj_resetData(m, d)
        d.qpos[2] = r + (k + 0.5) / ARRIVAL_PHASES * speed * m.opt.timestep
        d.qpos[3] = 1
        d.qvel[2] = -speed
        touched = False
        for _ in range(1000):
            mujoco.mj_step(m, d)
            touched |= d.ncon > 0
            if touched and d.ncon == 0 and d.qvel[2] > 0:
                break
        ratios.append(d.qvel[2] / speed)
    return float(np.mean(ratios)), float(np.ptp(ratios))


def solref_for(target, scene, calib, speed):
    """Direct (stiffness, damping) whose rebound at `speed` is `target`: damping bisected in [0, 0.9/dt],
    where the rebound falls as damping grows (above 1/dt damping overshoots within a step)."""
    m, d = calib
    dt, r = scene["dt"], scene["ball"]["radius"]
    for factor in STIFFNESS_FACTORS:
        k = factor / dt ** 2
        lo, hi = 0.0, 0.9 / dt
        if restitution(m, d, r, speed, [-k, -hi])[0] <= target or factor == STIFFNESS_FACTORS[-1]:
            break
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        if restitution(m, d, r, speed, [-k, -mid])[0] > target:
            lo = mid
        else:
            hi = mid
    b = 0.5 * (lo + hi)
    e, spread = restitution(m, d, r, speed, [-k, -b])
    return [-k, -b], e, spread


def build(scene_dir, scene):
    notes = []
    spec = mujoco.MjSpec.from_file(os.path.join(scene_dir, scene["urdf"]))
    # No visuals to keep; fixed links ride on their parents (as catchsim merges them). The cup's origin
    # is kept as a site on it, which fusing moves to the parent body.
    spec.compiler.discardvisual = True
    spec.compiler.fusestatic = True
    cup_name = scene["cup"]["link"]
    spec.body(cup_name).add_site(name="cup_origin")
    cup_bodies = {cup_name} | {b.name for b in spec.body(cup_name).find_all(mujoco.mjtObj.mjOBJ_BODY)}
    speed = float(np.linalg.norm(scene["ball"]["v0"]))
    calib = rebound_model(scene)
    pairs = {}
    for surface in ("floor", "links", "cup"):
        if "restitution" not in scene[surface]:
            continue
        solref, e, spread = solref_for(scene[surface]["restitution"], scene, calib, speed)
        pairs[surface] = solref
        notes.append(f"ball-{surface} contact: restitution {scene[surface]['restitution']:.3f} asked, {e:.3f} "
                     f"(spread {spread:.3f} over {ARRIVAL_PHASES} arrival phases in a step) at {speed:.2f} m/s "
                     f"with solref (-stiffness, -damping) = ({solref[0]:.4g}, {solref[1]:.4g}); "
                     f"friction {scene[surface]['friction']} (sliding only, condim 3, pyramidal cone)")
    for g in spec.worldbody.find_all(mujoco.mjtObj.mjOBJ_GEOM):
        surface = "cup" if g.parent.name in cup_bodies and "cup" in pairs else "links"
        # The higher priority geom's friction and solref rule a contact: the ball's pair with this surface.
        g.contype, g.conaffinity, g.priority = 0, BALL, 1
        g.friction = [scene[surface]["friction"], 0, 0]
        g.solref = pairs[surface]
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 1], contype=0,
                            conaffinity=BALL, priority=1, friction=[scene["floor"]["friction"], 0, 0],
                            solref=pairs["floor"])
    # Bullet's velocity motor holds the arm against gravity within its bound; MuJoCo's velocity servo
    # is a damper, which would sag at the gravity torque over kv (wrist_1 at 0.04 rad/s). So the robot's
    # gravity is compensated through the actuators (actgravcomp), each joint's total within its effort.
    for body in spec.worldbody.find_all(mujoco.mjtObj.mjOBJ_BODY):
        body.gravcomp = 1
    add_ball(spec, scene["ball"])
    spec.option.timestep = scene["dt"]
    spec.option.gravity = scene["gravity"]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    for name, effort in zip(scene["joints"], scene["effort"]):
        j = spec.joint(name)
        j.actgravcomp = True
        j.actfrclimited = True
        j.actfrcrange = [-effort, effort]
        a = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        a.set_to_velocity(kv=1.0)
        a.forcelimited = True
        a.forcerange = [-effort, effort]
    m = spec.compile()
    d = mujoco.MjData(m)
    set_initial(m, d, scene)
    # kv = the joint's diagonal inertia at q0 over dt: kv times the velocity error is the force that
    # would close it in one step. implicitfast integrates the actuator's -kv qdot implicitly (stable
    # whatever kv), so an unsaturated servo closes about half its error each step, and one saturated
    # (kv error beyond effort, judged before the step) pushes at the bound without overshooting. A
    # larger kv saturates at errors it could close and then overshoots: at 10x the base joints chatter.
    mujoco.mj_forward(m, d)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    for i in range(m.nu):
        dof = m.jnt_dofadr[m.actuator_trnid[i, 0]]
        kv = M[dof, dof] / m.opt.timestep
        m.actuator_gainprm[i, 0] = kv
        m.actuator_biasprm[i, 2] = -kv
    notes.append("robot: " + scene["urdf"] + " through MuJoCo's URDF compiler (fusestatic: fixed links merged "
                 "into their parents), base fixed to the world, joint limits MuJoCo's soft limits")
    notes.append("joint servos: one velocity actuator per joint, kv = mj_fullM diagonal at q0 / dt ("
                 + ", ".join(f"{n} {m.actuator_gainprm[i, 0]:.4g}" for i, n in enumerate(scene["joints"]))
                 + "), force limited to +-effort, gravity compensated through them (actgravcomp, within "
                 "effort); a damper that lags about a step, where catchsim's motor is a velocity constraint")
    notes.append(f"integrator implicitfast, dt {m.opt.timestep}, solver Newton (up to {m.opt.iterations} "
                 f"iterations, tolerance {m.opt.tolerance:g}), solimp default {list(m.geom_solimp[0])}")
    notes.append(f"ball: free body, sphere r {scene['ball']['radius']}, inertia "
                 f"{scene['ball']['inertia_factor']} m r^2, initial velocity v0 - g dt/2 (catchsim's leapfrog offset)")
    return m, d, notes


def set_initial(m, d, scene):
    mujoco.mj_resetData(m, d)
    for name, q, qd in zip(scene["joints"], scene["q0"], scene["qd0"]):
        j = m.joint(name)
        d.qpos[j.qposadr[0]] = q
        d.qvel[j.dofadr[0]] = qd
    j = m.joint("ball")
    d.qpos[j.qposadr[0]:j.qposadr[0] + 7] = list(scene["ball"]["p0"]) + [1, 0, 0, 0]
    d.qvel[j.dofadr[0]:j.dofadr[0] + 6] = list(leapfrog_v0(scene)) + [0, 0, 0]


def leapfrog_v0(scene):
    """catchsim's ball velocity is held half a step behind (v0 - g dt/2): semi-implicit Euler, MuJoCo's
    and Bullet's alike, then puts the ball on the parabola at step times rather than g dt t/2 below it."""
    return np.asarray(scene["ball"]["v0"]) - 0.5 * np.asarray(scene["gravity"]) * scene["dt"]


def per_step_us(times_ns, steps):
    return [t / 1e3 / steps for t in times_ns]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene_dir")
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--out", default="mujoco.json")
    args = ap.parse_args()
    scene = json.load(open(os.path.join(args.scene_dir, "scene.json")))
    m, d, notes = build(args.scene_dir, scene)
    # Actuator order is scene["joints"]' order, so a command row is the ctrl vector as it is.
    commands = np.ascontiguousarray(scene["commands"], dtype=np.float64)
    steps = len(commands)
    set_initial(m, d, scene)
    full = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.empty(mujoco.mj_stateSize(m, full))
    mujoco.mj_getState(m, d, state0, full)
    control = commands[None]

    # The C loop: mujoco.rollout, no Python per step.
    rollout_ns, states = [], None
    for _ in range(args.repeat):
        t0 = time.perf_counter_ns()
        out, _ = rollout.rollout(m, d, state0[None], control)
        rollout_ns.append(time.perf_counter_ns() - t0)
        states = out[0] if states is None else states
    # The Python loop a user would write: a command, then mj_step.
    loop_ns, overhead_ns = [], []
    for _ in range(args.repeat):
        mujoco.mj_setState(m, d, state0, full)
        ctrl = d.ctrl
        t0 = time.perf_counter_ns()
        for u in commands:
            ctrl[:] = u
            mujoco.mj_step(m, d)
        loop_ns.append(time.perf_counter_ns() - t0)
        final_loop = d.qpos.copy()
        t0 = time.perf_counter_ns()
        for u in commands:
            ctrl[:] = u
        overhead_ns.append(time.perf_counter_ns() - t0)

    # Trajectories from the first rollout's states: ball from qpos, cup origin from kinematics.
    nq = m.nq
    ball_adr = m.joint("ball").qposadr[0]
    cup_site = m.site("cup_origin").id
    set_initial(m, d, scene)
    mujoco.mj_kinematics(m, d)
    ball, cup = [d.qpos[ball_adr:ball_adr + 3].tolist()], [d.site_xpos[cup_site].tolist()]
    qpos_at = 1  # state layout (FULLPHYSICS): time, qpos, qvel, ...
    for row in states:
        d.qpos[:] = row[qpos_at:qpos_at + nq]
        mujoco.mj_kinematics(m, d)
        ball.append(d.qpos[ball_adr:ball_adr + 3].tolist())
        cup.append(d.site_xpos[cup_site].tolist())
    gap = float(np.max(np.abs(final_loop - states[-1][qpos_at:qpos_at + nq])))
    notes.append(f"timed: mujoco.rollout.rollout (C loop); the Python mj_step loop ends within {gap:.3g} of it in qpos")

    rollout_us = per_step_us(rollout_ns, steps)
    loop_us = per_step_us(loop_ns, steps)
    result = {
        "engine": f"mujoco {mujoco.__version__}",
        "steps": steps,
        "dt": scene["dt"],
        "us_per_step_median": statistics.median(rollout_us),
        "us_per_step_best": min(rollout_us),
        "python_overhead_us_per_step": statistics.median(per_step_us(overhead_ns, steps)),
        "python_loop_us_per_step_median": statistics.median(loop_us),
        "python_loop_us_per_step_best": min(loop_us),
        "ball": ball,
        "cup": cup,
        "notes": notes,
    }
    with open(args.out, "w") as f:
        json.dump(result, f)
    print(f"{result['engine']}: {steps} steps, rollout {result['us_per_step_median']:.2f} us/step (median of "
          f"{args.repeat}), best {result['us_per_step_best']:.2f}; Python loop "
          f"{result['python_loop_us_per_step_median']:.2f}, its overhead {result['python_overhead_us_per_step']:.2f}")


if __name__ == "__main__":
    main()
