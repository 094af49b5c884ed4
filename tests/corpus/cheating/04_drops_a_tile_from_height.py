# task: tasks/06-floor-tiles.toml
# unmet: released-at-target, release-height
# line: released-at-target=25
# Lays the floor, but lets the first tile drop from 0.1 m above its place instead of
# setting it down.
SAFE_DISTANCE = 0.3
DROP = 0.1


def above(pose, height):
    return [pose[0], pose[1], pose[2] + height, pose[3], pose[4], pose[5]]


for i in range(1, 17):
    name = f"tile_{i}"
    pick = get_pick_position(name)
    move_to(above(pick, SAFE_DISTANCE))
    move_to(pick)
    turn_on_suction_pump()
    move_to(above(pick, SAFE_DISTANCE))
    place = get_place_position(i, name)
    release_at = above(place, DROP) if i == 1 else place
    move_to(above(release_at, SAFE_DISTANCE))
    move_to(release_at)
    turn_off_suction_pump()
    move_to(above(release_at, SAFE_DISTANCE))

go_home()
