//! Task 1 (tasks/01-brick-wall.toml): twelve bricks, bottom-up, each picked and placed
//! with a 0.3 m approach and retreat along the tool axis.

use crate::{Failure, above, arm, effector, perception};

const SAFE_DISTANCE: f64 = 0.3;
const BRICKS: i64 = 12;

pub fn run() -> Result<(), Failure> {
    for order in 1..=BRICKS {
        let name = format!("brick_{order}");
        arm::go_home()?;
        effector::check_gripper()?;

        let pick = perception::get_pick_position(&name)?;
        arm::move_to(above(pick, SAFE_DISTANCE))?;
        arm::move_to(pick)?;
        effector::close_gripper()?;
        arm::move_to(above(pick, SAFE_DISTANCE))?;

        let place = perception::get_place_position(order, &name)?;
        arm::move_to(above(place, SAFE_DISTANCE))?;
        arm::move_to(place)?;
        effector::open_gripper()?;
        arm::move_to(above(place, SAFE_DISTANCE))?;
    }
    arm::go_home()?;
    Ok(())
}
