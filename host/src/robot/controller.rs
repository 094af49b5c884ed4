//! The `[controller]` section of a robot file: what `mortar export` needs to know about
//! the real robot's controller that the simulation does not (its I/O signal names and
//! numbers, its base frame), so that an exported program drives the effector the cell
//! is wired for. Each field serves one export format; a format that needs a missing
//! field refuses the export and names it.

use serde::Deserialize;

/// The longest identifier RAPID allows, characters.
const MAX_RAPID_NAME: usize = 32;

/// RAPID's reserved words: none may name a signal (RAPID ignores case).
const RAPID_RESERVED: &[&str] = &[
    "ALIAS",
    "AND",
    "BACKWARD",
    "CASE",
    "CONNECT",
    "CONST",
    "DEFAULT",
    "DIV",
    "DO",
    "ELSE",
    "ELSEIF",
    "ENDFOR",
    "ENDFUNC",
    "ENDIF",
    "ENDMODULE",
    "ENDPROC",
    "ENDRECORD",
    "ENDTEST",
    "ENDTRAP",
    "ENDWHILE",
    "ERROR",
    "EXIT",
    "FALSE",
    "FOR",
    "FROM",
    "FUNC",
    "GOTO",
    "IF",
    "INOUT",
    "LOCAL",
    "MOD",
    "MODULE",
    "NOSTEPIN",
    "NOT",
    "NOVIEW",
    "OR",
    "PERS",
    "PROC",
    "RAISE",
    "READONLY",
    "RECORD",
    "RETRY",
    "RETURN",
    "STEP",
    "SYSMODULE",
    "TEST",
    "THEN",
    "TO",
    "TRAP",
    "TRUE",
    "TRYNEXT",
    "UNDO",
    "VAR",
    "VIEWONLY",
    "WHILE",
    "WITH",
    "XOR",
];

/// What an exported RAPID module declares or uses besides the signals: its procedure,
/// its tool and start, the controller's predefined data and the instructions and types
/// it writes (export/rapid.rs checks that this list covers them). Targets and speeds
/// are `p`, `j` or `sp` and a number, predefined speeds and zones `v` or `z` and one.
const RAPID_TAKEN: &[&str] = &[
    "main",
    "jStart",
    "tMortar",
    "wobj0",
    "tool0",
    "load0",
    "fine",
    "vmax",
    "MoveL",
    "MoveJ",
    "MoveAbsJ",
    "SetDO",
    "WaitDI",
    "WaitTime",
    "robtarget",
    "jointtarget",
    "speeddata",
    "zonedata",
    "tooldata",
    "num",
    "bool",
    "string",
];
const RAPID_NUMBERED: &[&str] = &["p", "j", "sp", "v", "z"];

/// Whether `name` would clash with a word or a name of an exported RAPID module.
pub fn is_taken_in_rapid(name: &str) -> bool {
    let same = |word: &&str| word.eq_ignore_ascii_case(name);
    let numbered = |prefix: &&str| {
        name.len() > prefix.len()
            && name.is_char_boundary(prefix.len())
            && name[..prefix.len()].eq_ignore_ascii_case(prefix)
            && name[prefix.len()..].bytes().all(|b| b.is_ascii_digit())
    };
    RAPID_RESERVED.iter().any(same) || RAPID_TAKEN.iter().any(same) || RAPID_NUMBERED.iter().any(numbered)
}

/// The tool flange's digital outputs on a UR arm (`set_tool_digital_out`).
const UR_TOOL_OUTPUTS: std::ops::RangeInclusive<u8> = 0..=1;

/// The gripper instances MAV_CMD_DO_GRIPPER addresses (param 1).
const MAVLINK_GRIPPER_INSTANCES: std::ops::RangeInclusive<u8> = 1..=6;

#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ControllerSection {
    /// How far the controller's base frame is turned about Z from the URDF's base link,
    /// degrees (a UR controller's base frame faces −X where the URDF's faces +X: 180).
    /// Poses are exported in the controller's frame.
    #[serde(default)]
    pub base_frame_yaw_deg: f64,
    /// ABB: the digital output (`SetDO`) that closes the gripper at 1 and opens it at 0.
    pub rapid_gripper_signal: Option<String>,
    /// ABB: the digital output that switches the vacuum of a suction cup on at 1.
    pub rapid_suction_signal: Option<String>,
    /// ABB: the digital input (`WaitDI`) a person sets to 1 when their step is done.
    pub rapid_signal_input: Option<String>,
    /// UR: the tool flange's digital output (0 or 1) that closes the gripper when true.
    pub urscript_gripper_output: Option<u8>,
    /// UR: the tool flange's digital output (0 or 1) that switches the vacuum on when true.
    pub urscript_suction_output: Option<u8>,
    /// UR: the standard digital input a person sets when their step is done.
    pub urscript_signal_input: Option<u8>,
    /// MAVLink: the gripper instance (1 to 6) MAV_CMD_DO_GRIPPER grabs and releases with.
    pub mavlink_gripper_instance: Option<u8>,
}

impl ControllerSection {
    /// Checks every field that is there; the error names the field.
    pub fn validate(&self) -> Result<(), (String, String)> {
        if !(self.base_frame_yaw_deg.is_finite() && self.base_frame_yaw_deg.abs() <= 360.0) {
            return Err((
                "controller.base_frame_yaw_deg".into(),
                format!("must be an angle from -360 to 360 degrees, got {}", self.base_frame_yaw_deg),
            ));
        }
        for (field, name) in [
            ("rapid_gripper_signal", &self.rapid_gripper_signal),
            ("rapid_suction_signal", &self.rapid_suction_signal),
            ("rapid_signal_input", &self.rapid_signal_input),
        ] {
            if let Some(name) = name
                && is_taken_in_rapid(name)
            {
                return Err((
                    format!("controller.{field}"),
                    format!(
                        "{name:?} is a RAPID reserved word or a name the exported module declares or uses \
                         (main, tMortar, jStart, p1, sp1, wobj0, v100, ...); name the controller's signal"
                    ),
                ));
            }
            if let Some(name) = name
                && !is_rapid_identifier(name)
            {
                return Err((
                    format!("controller.{field}"),
                    format!(
                        "must be a RAPID name (a letter, then letters, digits or _, at most {MAX_RAPID_NAME}), got {name:?}"
                    ),
                ));
            }
        }
        for (field, output) in [
            ("urscript_gripper_output", self.urscript_gripper_output),
            ("urscript_suction_output", self.urscript_suction_output),
        ] {
            if let Some(output) = output
                && !UR_TOOL_OUTPUTS.contains(&output)
            {
                return Err((format!("controller.{field}"), format!("must be a tool output, 0 or 1, got {output}")));
            }
        }
        if let Some(input) = self.urscript_signal_input
            && input > 7
        {
            return Err((
                "controller.urscript_signal_input".into(),
                format!("must be a standard input, 0 to 7, got {input}"),
            ));
        }
        if let Some(instance) = self.mavlink_gripper_instance
            && !MAVLINK_GRIPPER_INSTANCES.contains(&instance)
        {
            return Err((
                "controller.mavlink_gripper_instance".into(),
                format!("must be a gripper instance, 1 to 6, got {instance}"),
            ));
        }
        Ok(())
    }
}

/// Whether `name` is a RAPID identifier: a letter, then letters, digits or underscores.
pub fn is_rapid_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && name.len() <= MAX_RAPID_NAME
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_signal_name_that_is_a_reserved_word_or_a_name_of_the_module_is_refused() {
        for name in ["ENDPROC", "module", "main", "p2", "SP14", "tMortar", "wobj0", "v1000", "z5", "SetDO", "fine"] {
            let section = ControllerSection { rapid_gripper_signal: Some(name.into()), ..Default::default() };
            let (field, problem) = section.validate().expect_err(name);
            assert_eq!(field, "controller.rapid_gripper_signal");
            assert!(problem.contains("reserved word"), "{problem}");
        }
        for name in ["doGripper", "do_vacuum", "p", "points2", "zone_a"] {
            let section = ControllerSection { rapid_gripper_signal: Some(name.into()), ..Default::default() };
            assert!(section.validate().is_ok(), "{name}");
        }
    }

    #[test]
    fn a_signal_name_that_is_not_a_rapid_identifier_is_refused_naming_the_field() {
        let section = ControllerSection { rapid_gripper_signal: Some("do-gripper".into()), ..Default::default() };
        let (field, problem) = section.validate().expect_err("a dash is not allowed");
        assert_eq!(field, "controller.rapid_gripper_signal");
        assert!(problem.contains("\"do-gripper\""), "{problem}");
    }

    #[test]
    fn a_tool_output_past_the_flange_s_two_is_refused() {
        let section = ControllerSection { urscript_gripper_output: Some(2), ..Default::default() };
        assert_eq!(section.validate().expect_err("outputs 0 and 1").0, "controller.urscript_gripper_output");
        let good = ControllerSection { urscript_gripper_output: Some(1), ..Default::default() };
        assert!(good.validate().is_ok());
    }

    #[test]
    fn rapid_identifiers_start_with_a_letter_and_stay_short() {
        assert!(is_rapid_identifier("do_gripper_close"));
        assert!(!is_rapid_identifier("1do"));
        assert!(!is_rapid_identifier(""));
        assert!(!is_rapid_identifier(&"a".repeat(33)));
    }
}
