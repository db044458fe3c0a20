//! The built-in scenarios, embedded from `assets/scenarios/` so the binary stands alone.

/// A scenario shipped with the program, usable by name wherever a path is.
#[derive(Debug, Clone, Copy)]
pub struct BuiltinScenario {
    /// The name used on the command line (`paper-slope`).
    pub key: &'static str,
    /// The TOML text.
    pub toml: &'static str,
}

/// All built-in scenarios, the paper's two first.
pub const BUILTIN: &[BuiltinScenario] = &[
    BuiltinScenario {
        key: "paper-flat",
        toml: include_str!("../../../../assets/scenarios/paper-flat.toml"),
    },
    BuiltinScenario {
        key: "paper-slope",
        toml: include_str!("../../../../assets/scenarios/paper-slope.toml"),
    },
    BuiltinScenario {
        key: "circle-slope",
        toml: include_str!("../../../../assets/scenarios/circle-slope.toml"),
    },
    BuiltinScenario {
        key: "heavy-payload",
        toml: include_str!("../../../../assets/scenarios/heavy-payload.toml"),
    },
    BuiltinScenario {
        key: "icy-slope",
        toml: include_str!("../../../../assets/scenarios/icy-slope.toml"),
    },
    BuiltinScenario {
        key: "paper-typos",
        toml: include_str!("../../../../assets/scenarios/paper-typos.toml"),
    },
    BuiltinScenario {
        key: "identify-slope",
        toml: include_str!("../../../../assets/scenarios/identify-slope.toml"),
    },
    BuiltinScenario {
        key: "payload-shift",
        toml: include_str!("../../../../assets/scenarios/payload-shift.toml"),
    },
    BuiltinScenario {
        key: "push-recovery",
        toml: include_str!("../../../../assets/scenarios/push-recovery.toml"),
    },
];

/// The built-in scenario called `key`, if any.
pub fn find(key: &str) -> Option<&'static BuiltinScenario> {
    BUILTIN.iter().find(|b| b.key == key)
}

/// The defaults every file is merged onto: the `paper-flat` scenario.
pub fn defaults_toml() -> &'static str {
    BUILTIN[0].toml
}
