//! The quadrotor's flight model: its limits, how long a flight takes and the power it
//! draws.
//!
//! Flights are straight lines between hover points, timed by one trapezoidal profile
//! along the line, its top speed and acceleration the largest that keep the speed
//! (and the acceleration) within the limits as a vector and in its horizontal and
//! vertical parts, plus a settling time to hover steadily at the end. Power comes from
//! momentum theory: hovering with total mass m needs thrust T = m·g and draws
//!
//!   P_hover = T^1.5 / (FM · η · sqrt(2 · ρ · A))
//!
//! (A: the rotors' total disc area, ρ: air density, FM: the rotors' figure of merit,
//! η: motor and controller efficiency), so it grows with the payload as m^1.5. Slow
//! forward flight is counted at hover power; climbing adds m·g·Δz / η. The landing
//! legs retract after take-off and are left out of the collision model in flight.

use serde::Deserialize;

use crate::robot::description::positive;
use crate::robot::motion::trapezoid_duration;

pub const GRAVITY_M_S2: f64 = 9.81;
const AIR_DENSITY_KG_M3: f64 = 1.225;

/// The `[flight]` section of a UAV's file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightSection {
    /// Take-off mass without tool and payload, kilograms.
    pub mass_kg: f64,
    /// All rotors together at full throttle, newtons.
    pub max_thrust_n: f64,
    /// Thrust-to-weight ratio kept in reserve for control while carrying; it sets the payload limit.
    pub control_margin: f64,
    pub rotor_count: u32,
    pub rotor_radius_m: f64,
    pub figure_of_merit: f64,
    /// The airframe with its rotors, as a box: X, Y, Z extent, metres.
    pub body_size_m: [f64; 3],
    /// Landing legs below the airframe, metres.
    pub leg_height_m: f64,
    pub max_speed_m_s: f64,
    pub max_vertical_speed_m_s: f64,
    pub max_accel_m_s2: f64,
    /// Lowest and highest flight altitude of the airframe's underside, metres.
    pub min_altitude_m: f64,
    pub max_altitude_m: f64,
    /// Height of the tool centre point above the landing spot after take-off, metres.
    pub take_off_height_m: f64,
    /// Time to come to a steady hover at the end of a flight, seconds.
    pub hover_settle_s: f64,
    /// Largest step between checked points of a flight, metres.
    pub check_step_m: f64,
}

impl FlightSection {
    pub fn validate(&self) -> Result<(), (String, String)> {
        for (field, value) in [
            ("flight.mass_kg", self.mass_kg),
            ("flight.max_thrust_n", self.max_thrust_n),
            ("flight.control_margin", self.control_margin),
            ("flight.rotor_radius_m", self.rotor_radius_m),
            ("flight.figure_of_merit", self.figure_of_merit),
            ("flight.body_size_m[0]", self.body_size_m[0]),
            ("flight.body_size_m[1]", self.body_size_m[1]),
            ("flight.body_size_m[2]", self.body_size_m[2]),
            ("flight.leg_height_m", self.leg_height_m),
            ("flight.max_speed_m_s", self.max_speed_m_s),
            ("flight.max_vertical_speed_m_s", self.max_vertical_speed_m_s),
            ("flight.max_accel_m_s2", self.max_accel_m_s2),
            ("flight.max_altitude_m", self.max_altitude_m),
            ("flight.take_off_height_m", self.take_off_height_m),
            ("flight.check_step_m", self.check_step_m),
        ] {
            positive(field, value)?;
        }
        if self.rotor_count == 0 {
            return Err(("flight.rotor_count".into(), "must be at least 1".into()));
        }
        if self.max_thrust_n / (self.mass_kg * GRAVITY_M_S2) < self.control_margin {
            return Err((
                "flight.max_thrust_n".into(),
                format!("cannot lift the airframe with the control margin {}", self.control_margin),
            ));
        }
        if !(0.0..self.max_altitude_m).contains(&self.min_altitude_m) {
            return Err(("flight.min_altitude_m".into(), "must be at least 0 and below max_altitude_m".into()));
        }
        Ok(())
    }

    /// The heaviest tool and payload together the thrust can carry with its control
    /// margin, kilograms.
    pub fn payload_limit_kg(&self) -> f64 {
        self.max_thrust_n / (GRAVITY_M_S2 * self.control_margin) - self.mass_kg
    }

    /// Electrical power to hover with `carried_kg` (tool and payload) under the airframe, watts.
    pub fn hover_power_w(&self, carried_kg: f64, efficiency: f64) -> f64 {
        let thrust = (self.mass_kg + carried_kg) * GRAVITY_M_S2;
        let disc_area = self.rotor_count as f64 * std::f64::consts::PI * self.rotor_radius_m.powi(2);
        thrust.powf(1.5) / (self.figure_of_merit * efficiency * (2.0 * AIR_DENSITY_KG_M3 * disc_area).sqrt())
    }

    /// Time of a straight flight of `horizontal_m` and `vertical_m` (signed), ending in a
    /// steady hover, seconds: one trapezoid along the line, so that a diagonal flight is
    /// no faster as a vector than `max_speed_m_s` (timing each axis on its own would let
    /// the two parts add up beyond it).
    pub fn flight_duration_s(&self, horizontal_m: f64, vertical_m: f64) -> f64 {
        let length = horizontal_m.hypot(vertical_m);
        if length <= 0.0 {
            return self.hover_settle_s;
        }
        let (across, up) = (horizontal_m.abs() / length, vertical_m.abs() / length);
        let speed = along_line(self.max_speed_m_s, self.max_vertical_speed_m_s, across, up);
        let accel = along_line(self.max_accel_m_s2, self.max_accel_m_s2, across, up);
        trapezoid_duration(length, speed, accel) + self.hover_settle_s
    }

    /// Height of the airframe's centre above its landing spot when it stands on its legs.
    pub fn landed_centre_height_m(&self) -> f64 {
        self.leg_height_m + self.body_size_m[2] / 2.0
    }
}

/// The largest magnitude along a line whose unit direction has horizontal part
/// `across` and vertical part `up` that keeps the magnitude and the horizontal part
/// within `limit` and the vertical part within `vertical_limit`.
fn along_line(limit: f64, vertical_limit: f64, across: f64, up: f64) -> f64 {
    let mut largest = limit;
    if across > 0.0 {
        largest = largest.min(limit / across);
    }
    if up > 0.0 {
        largest = largest.min(vertical_limit / up);
    }
    largest
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quadrotor() -> FlightSection {
        FlightSection {
            mass_kg: 1.0,
            max_thrust_n: 19.62,
            control_margin: 1.4,
            rotor_count: 4,
            rotor_radius_m: 0.127,
            figure_of_merit: 0.7,
            body_size_m: [0.5, 0.5, 0.1],
            leg_height_m: 0.2,
            max_speed_m_s: 2.0,
            max_vertical_speed_m_s: 1.0,
            max_accel_m_s2: 2.0,
            min_altitude_m: 0.1,
            max_altitude_m: 5.0,
            take_off_height_m: 1.0,
            hover_settle_s: 0.5,
            check_step_m: 0.01,
        }
    }

    #[test]
    fn the_payload_limit_follows_from_thrust_and_margin() {
        // 19.62 N / (9.81 · 1.4) = 1.4286 kg of total mass, 1 kg of it airframe.
        assert!((quadrotor().payload_limit_kg() - (2.0 / 1.4 - 1.0)).abs() < 1e-12);
    }

    #[test]
    fn hover_power_grows_with_mass_to_the_power_one_and_a_half() {
        let uav = quadrotor();
        let (empty, loaded) = (uav.hover_power_w(0.0, 0.8), uav.hover_power_w(0.3, 0.8));
        assert!((loaded / empty - 1.3_f64.powf(1.5)).abs() < 1e-12);
        // 9.81^1.5 / (0.7 · 0.8 · sqrt(2 · 1.225 · 4π · 0.127²)) ≈ 77.9 W.
        assert!((empty - 77.9).abs() < 0.1, "{empty}");
    }

    #[test]
    fn a_flight_is_timed_along_its_line_plus_settling() {
        let uav = quadrotor();
        // √17 m along the line; 1 m up in √17 m leaves the 2 m/s speed limit binding:
        // √17 / 2 + 2 / 2 s, and 0.5 s to settle.
        let expected = 17_f64.sqrt() / 2.0 + 1.0 + 0.5;
        assert!((uav.flight_duration_s(4.0, 1.0) - expected).abs() < 1e-12);
    }

    #[test]
    fn straight_across_or_straight_up_takes_one_axis_s_trapezoid() {
        let uav = quadrotor();
        // 4 m across at 2 m/s, 2 m/s²: 2 + 1 = 3 s; 1 m up at 1 m/s: 1 + 0.5 = 1.5 s.
        assert!((uav.flight_duration_s(4.0, 0.0) - 3.5).abs() < 1e-12);
        assert!((uav.flight_duration_s(0.0, -1.0) - 2.0).abs() < 1e-12);
        assert_eq!(uav.flight_duration_s(0.0, 0.0), 0.5);
    }

    /// The top speed of a rest-to-rest trapezoid of `length` at `accel` that takes
    /// `duration`: the smaller root of v² − a·T·v + a·L = 0 (T = L/v + v/a), or the
    /// triangle's peak √(a·L) where the two roots meet.
    fn peak_speed(length: f64, duration: f64, accel: f64) -> f64 {
        let discriminant = (accel * duration).powi(2) - 4.0 * accel * length;
        (accel * duration - discriminant.max(0.0).sqrt()) / 2.0
    }

    #[test]
    fn no_diagonal_flight_is_faster_than_a_limit_as_a_vector_or_by_axis() {
        let mut uav = quadrotor();
        (uav.max_speed_m_s, uav.max_vertical_speed_m_s) = (1.5, 0.8);
        for degrees in (0..=90).step_by(5) {
            let angle = f64::from(degrees).to_radians();
            let (across, up) = (6.0 * angle.cos(), 6.0 * angle.sin());
            let cruise = uav.flight_duration_s(across, up) - uav.hover_settle_s;
            let peak = peak_speed(6.0, cruise, uav.max_accel_m_s2);
            assert!(peak <= uav.max_speed_m_s + 1e-9, "{degrees}°: {peak} m/s along the line");
            assert!(peak * angle.cos() <= uav.max_speed_m_s + 1e-9, "{degrees}°: across");
            assert!(peak * angle.sin() <= uav.max_vertical_speed_m_s + 1e-9, "{degrees}°: up");
        }
    }
}
