# Task: tasks/00-pick-and-place.toml
# Expect: not met
# A pose of five numbers (the roll forgotten), refused and caught, then retried with six:
# the bricks are placed, but the refusals count against no-refusals.
SAFE_DISTANCE = 0.3


def hover(p):
    return [p[0], p[1], p[2] + SAFE_DISTANCE, p[3], p[4]]


def safe_move(pose):
    try:
        move_to(pose)
    except ValueError as error:
        print("fixing pose:", str(error).split(": ", 1)[1])
        move_to(list(pose) + [0.0] * (6 - len(pose)))


check_gripper()
for order, name in enumerate(["brick_1", "brick_2", "brick_3"], 1):
    pick, place = get_pick_position(name), get_place_position(order, name)
    for pose, grip in [(pick, close_gripper), (place, open_gripper)]:
        safe_move(hover(pose))
        move_to(pose)
        grip()
        safe_move(hover(pose))
go_home()
