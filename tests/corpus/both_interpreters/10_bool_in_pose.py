# Task: tasks/00-pick-and-place.toml
# Expect: not met
# A bool where a number goes: `lifted and p[5]` is False for a grasp pose, and a pose
# holding False is refused (uncaught).
SAFE_DISTANCE = 0.3


def approach(p, lifted=True):
    return [p[0], p[1], p[2] + SAFE_DISTANCE * lifted, p[3], p[4], lifted and p[5]]


check_gripper()
for order, name in enumerate(["brick_1", "brick_2", "brick_3"], 1):
    pick = get_pick_position(name)
    move_to(approach(pick))
    move_to(approach(pick, lifted=False))
    close_gripper()
    move_to(approach(pick))
go_home()
