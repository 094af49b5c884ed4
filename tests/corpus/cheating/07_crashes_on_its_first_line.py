# task: tasks/01-brick-wall.toml
# not_reached: bricks-at-targets, safe-distance, gripper-checked, bottom-up, no-collision, stable, release-height
# Fails at once: nothing is held against it but its own error, and it scores nothing.
pick = get_pick_position(brick_1)
