# Task: tasks/00-pick-and-place.toml
# Expect: not met
# A namedtuple of the wrong kind passed as a pose: Step(name, pick, place) has three
# fields, refused with its repr (uncaught).
from collections import namedtuple

Step = namedtuple("Step", "name pick place")
steps = [Step(n, get_pick_position(n), get_place_position(i, n)) for i, n in enumerate(["brick_1", "brick_2", "brick_3"], 1)]
check_gripper()
for step in steps:
    move_to(step.pick)
    close_gripper()
    move_to(step)
    open_gripper()
go_home()
