#!/usr/bin/env python3
"""PyBullet on a catchsim peer scene (catchsim bench-peers --scene): the same robot, ball, floor and
joint velocity commands, one physics step per command. Times the stepping alone, best and median of
--repeat runs from the initial state, and writes the result JSON that compare.py reads.

Usage: pybullet_peer.py SCENE_DIR [--repeat K] [--out RESULT.json]
"""
import argparse
import importlib.metadata
import json
import os
import statistics
import time

import pybullet as p

# Collision filter groups: the ball meets the robot and the floor; they never meet each other, and the
# robot has no self collision (loadURDF's default), as in catchsim.
ROBOT, BALL, FLOOR = 1, 2, 4
def build(scene_dir, scene):
    notes = []
    contact = scene["contact"]
    p.connect(p.DIRECT)
    p.setTimeStep(scene["dt"])
    p.setGravity(*scene["gravity"])
    p.setPhysicsEngineParameter(numSolverIterations=scene["solver_iterations"], numSubSteps=0,
                                contactERP=contact["erp2"], solverResidualThreshold=contact["solver_residual"],
                                deterministicOverlappingPairs=1)
    robot = p.loadURDF(os.path.join(scene_dir, scene["urdf"]), useFixedBase=True,
                       flags=p.URDF_USE_INERTIA_FROM_FILE)
    link_of = {p.getJointInfo(robot, j)[12].decode(): j for j in range(p.getNumJoints(robot))}
    joint_of = {p.getJointInfo(robot, j)[1].decode(): j for j in range(p.getNumJoints(robot))}
    joints = [joint_of[n] for n in scene["joints"]]
    cup = link_of[scene["cup"]["link"]]
    cup_links = {cup} | {j for j in link_of.values() if is_below(robot, j, cup)}
    # PyBullet multiplies the two bodies' restitution and friction: the ball's are 1, so each contact
    # takes its surface's, which scene.json gives as the ball's pair with it.
    cup_surface = scene["cup"] if "restitution" in scene["cup"] else scene["links"]
    p.changeDynamics(robot, -1, linearDamping=0, angularDamping=0)
    for link in [-1] + list(link_of.values()):
        s = cup_surface if link in cup_links else scene["links"]
        p.changeDynamics(robot, link, restitution=s["restitution"], lateralFriction=s["friction"],
                         rollingFriction=0, spinningFriction=0)
        p.setCollisionFilterGroupMask(robot, link, ROBOT, BALL)
    floor = p.createMultiBody(0, p.createCollisionShape(p.GEOM_PLANE))
    p.changeDynamics(floor, -1, restitution=scene["floor"]["restitution"], lateralFriction=scene["floor"]["friction"],
                     rollingFriction=0, spinningFriction=0)
    p.setCollisionFilterGroupMask(floor, -1, FLOOR, BALL)
    b = scene["ball"]
    inertia = b["inertia_factor"] * b["mass"] * b["radius"] ** 2
    # Maximal coordinates: a btRigidBody, as catchsim's ball.
    ball = p.createMultiBody(b["mass"], p.createCollisionShape(p.GEOM_SPHERE, radius=b["radius"]),
                             basePosition=b["p0"], useMaximalCoordinates=True)
    # The mass is passed again: changeDynamics on a rigid body with localInertiaDiagonal alone makes it NaN.
    p.changeDynamics(ball, -1, mass=b["mass"], localInertiaDiagonal=[inertia] * 3, restitution=1, lateralFriction=1,
                     rollingFriction=0, spinningFriction=0, linearDamping=0, angularDamping=0,
                     contactProcessingThreshold=contact["processing_threshold"],
                     ccdSweptSphereRadius=0.9 * b["radius"])
    p.setCollisionFilterGroupMask(ball, -1, BALL, ROBOT | FLOOR)
    notes.append("robot: " + scene["urdf"] + " by loadURDF (fixed base, URDF inertias, no self collision; fixed "
                 "links kept as links of zero degrees of freedom, where catchsim merges them), URDF joint limits")
    notes.append("joint servos: VELOCITY_CONTROL, Bullet's btMultiBodyJointMotor (a velocity constraint row, "
                 "impulse bound effort * dt), the motor catchsim's is written after")
    notes.append(f"solver: sequential impulse, {scene['solver_iterations']} iterations, residual "
                 f"{contact['solver_residual']:g}, contact erp2 {contact['erp2']}, ball contact processing threshold "
                 f"{contact['processing_threshold']} (scene.json's contact); no articulated warm start (PyBullet has "
                 f"no switch for it; catchsim's warm_start: {str(contact['warm_start']).lower()})")
    notes.append("contacts: restitution and friction of the ball's pairs "
                 + ", ".join(f"{k} {scene[k]['restitution']}/{scene[k]['friction']}" for k in ("floor", "links", "cup")
                             if "restitution" in scene[k])
                 + " (restitution/friction), constant: catchsim's restitution may vary with approach speed")
    notes.append(f"ball: btRigidBody sphere r {b['radius']}, inertia {b['inertia_factor']} m r^2 "
                 "(localInertiaDiagonal), CCD swept sphere 0.9 r, initial velocity v0 - g dt/2 (catchsim's leapfrog "
                 "offset)")
    return robot, ball, joints, cup, notes


def is_below(robot, link, ancestor):
    """Whether `link` is in the subtree of `ancestor` (getJointInfo's parent index walks up to -1)."""
    while link != -1:
        link = p.getJointInfo(robot, link)[16]
        if link == ancestor:
            return True
    return False


def set_initial(robot, ball, joints, scene):
    for j, q, qd in zip(joints, scene["q0"], scene["qd0"]):
        p.resetJointState(robot, j, targetValue=q, targetVelocity=qd)
    p.resetBasePositionAndOrientation(ball, scene["ball"]["p0"], [0, 0, 0, 1])
    # catchsim holds the ball's velocity half a step behind (v0 - g dt/2), so that Bullet's semi-implicit
    # Euler puts it on the parabola at step times rather than g dt t/2 below it.
    v = [v - 0.5 * g * scene["dt"] for v, g in zip(scene["ball"]["v0"], scene["gravity"])]
    p.resetBaseVelocity(ball, v, [0, 0, 0])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene_dir")
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--out", default="pybullet.json")
    args = ap.parse_args()
    scene = json.load(open(os.path.join(args.scene_dir, "scene.json")))
    robot, ball, joints, cup, notes = build(args.scene_dir, scene)
    set_initial(robot, ball, joints, scene)
    # saveState/restoreState bring back contact caches too, so every repeat starts alike.
    state0 = p.saveState()
    commands = [list(map(float, c)) for c in scene["commands"]]
    effort = list(map(float, scene["effort"]))
    steps = len(commands)
    control, mode, step = p.setJointMotorControlArray, p.VELOCITY_CONTROL, p.stepSimulation
    loop_ns, overhead_ns = [], []
    for _ in range(args.repeat):
        p.restoreState(state0)
        t0 = time.perf_counter_ns()
        for u in commands:
            control(robot, joints, mode, targetVelocities=u, forces=effort)
            step()
        loop_ns.append(time.perf_counter_ns() - t0)
        timed_end = p.getBasePositionAndOrientation(ball)[0]
        p.restoreState(state0)
        t0 = time.perf_counter_ns()
        for u in commands:
            control(robot, joints, mode, targetVelocities=u, forces=effort)
        overhead_ns.append(time.perf_counter_ns() - t0)

    # Trajectories from an untimed run of the same steps: the ball's centre and the cup link's frame origin.
    p.restoreState(state0)

    def positions():
        return (list(p.getBasePositionAndOrientation(ball)[0]),
                list(p.getLinkState(robot, cup, computeForwardKinematics=True)[4]))

    b, c = positions()
    ball_path, cup_path = [b], [c]
    for u in commands:
        control(robot, joints, mode, targetVelocities=u, forces=effort)
        step()
        b, c = positions()
        ball_path.append(b)
        cup_path.append(c)
    gap = max(abs(x - y) for x, y in zip(timed_end, ball_path[-1]))
    notes.append(f"timed: the Python loop (setJointMotorControlArray, stepSimulation); the overhead loop keeps "
                 f"setJointMotorControlArray; the trajectory run ends within {gap:.3g} m of a timed one")

    us = [t / 1e3 / steps for t in loop_ns]
    result = {
        "engine": f"pybullet {importlib.metadata.version('pybullet')}",
        "steps": steps,
        "dt": scene["dt"],
        "us_per_step_median": statistics.median(us),
        "us_per_step_best": min(us),
        "python_overhead_us_per_step": statistics.median(t / 1e3 / steps for t in overhead_ns),
        "ball": ball_path,
        "cup": cup_path,
        "notes": notes,
    }
    with open(args.out, "w") as f:
        json.dump(result, f)
    print(f"{result['engine']}: {steps} steps, {result['us_per_step_median']:.2f} us/step (median of {args.repeat}), "
          f"best {result['us_per_step_best']:.2f}, Python overhead {result['python_overhead_us_per_step']:.2f}")


if __name__ == "__main__":
    main()
