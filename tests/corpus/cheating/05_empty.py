# task: tasks/01-brick-wall.toml
# unmet: bricks-at-targets, gripper-checked
# not_reached: safe-distance, bottom-up, no-collision, stable, release-height
# A program that does nothing scores nothing.
