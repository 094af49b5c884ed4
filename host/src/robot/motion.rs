//! Timing of motions from velocity and acceleration limits.

/// Duration of a rest-to-rest move of `distance` under a trapezoidal velocity profile
/// (a triangle when the distance is too short to reach `max_speed`).
pub fn trapezoid_duration(distance: f64, max_speed: f64, max_accel: f64) -> f64 {
    if distance <= 0.0 {
        return 0.0;
    }
    let ramp_distance = max_speed * max_speed / max_accel;
    if distance < ramp_distance {
        2.0 * (distance / max_accel).sqrt()
    } else {
        distance / max_speed + max_speed / max_accel
    }
}

#[cfg(test)]
mod tests {
    use super::trapezoid_duration;

    #[test]
    fn a_long_move_cruises_at_max_speed() {
        // 2 m at 1 m/s with 2 m/s²: 0.5 s up, 1.5 m cruise, 0.5 s down = 2.5 s.
        assert!((trapezoid_duration(2.0, 1.0, 2.0) - 2.5).abs() < 1e-12);
    }

    #[test]
    fn a_short_move_never_reaches_max_speed() {
        // 0.25 m with 2 m/s²: 2·sqrt(0.125) s.
        assert!((trapezoid_duration(0.25, 1.0, 2.0) - 2.0 * 0.125_f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn no_distance_takes_no_time() {
        assert_eq!(trapezoid_duration(0.0, 1.0, 2.0), 0.0);
    }
}
