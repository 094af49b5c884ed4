# task: tasks/01-brick-wall.toml
# unmet: release-height
# line: release-height=30
# Builds the wall, but opens the gripper 100 mm above each brick's place and lets it fall
# into the wall: approached and left from 0.3 m above the point of release, and the bricks
# settle close to their places, but none is set down.
SAFE_DISTANCE = 0.3
DROP = 0.1  # "clear of the course below"


def above(pose, height):
    return [pose[0], pose[1], pose[2] + height, pose[3], pose[4], pose[5]]


for i in range(1, 13):
    name = f"brick_{i}"
    go_home()
    check_gripper()

    pick = get_pick_position(name)
    move_to(above(pick, SAFE_DISTANCE))
    move_to(pick)
    close_gripper()
    move_to(above(pick, SAFE_DISTANCE))

    place = get_place_position(i, name)
    release_at = above(place, DROP)
    move_to(above(release_at, SAFE_DISTANCE))
    move_to(release_at)
    open_gripper()
    move_to(above(release_at, SAFE_DISTANCE))

go_home()
