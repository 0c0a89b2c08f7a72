//! From the command line's protocol options to a [`humos_core::Protocol`].

use humos_core::Protocol;

use crate::args::ProtocolArgs;

/// The chosen preset with every given override applied. The preset's name
/// is kept (outputs record the name beside every parameter, so an override
/// is visible there); ranges are checked again by `Evaluator::new`.
pub fn from_args(args: &ProtocolArgs) -> Protocol {
    let preset = args.protocol.clone();
    Protocol {
        eval_fps: args.fps.or(preset.eval_fps),
        mass_kg: args.mass_kg.unwrap_or(preset.mass_kg),
        gravity_m_s2: args.gravity.unwrap_or(preset.gravity_m_s2),
        pressure_alpha: args.pressure_alpha.unwrap_or(preset.pressure_alpha),
        pressure_gamma: args.pressure_gamma.unwrap_or(preset.pressure_gamma),
        pressure_points: args.pressure_points.unwrap_or(preset.pressure_points),
        pressure_seed: args.seed.unwrap_or(preset.pressure_seed),
        ..preset
    }
}

#[cfg(test)]
mod tests {
    use clap::Parser;

    use super::*;
    use crate::args::{Cli, Command};

    fn protocol_of(argv: &[&str]) -> Protocol {
        let cli = Cli::try_parse_from(argv).expect("valid command line");
        let Command::Eval(eval) = cli.command else {
            panic!("expected the eval command");
        };
        from_args(&eval.protocol)
    }

    #[test]
    fn presets_are_used_unchanged_without_overrides() {
        assert_eq!(protocol_of(&["humos", "eval", "a.npz"]), Protocol::humos());
        assert_eq!(
            protocol_of(&["humos", "eval", "--protocol", "exact", "a.npz"]),
            Protocol::exact()
        );
        assert_eq!(
            protocol_of(&["humos", "eval", "--protocol", "EXACT", "a.npz"]),
            Protocol::exact()
        );
    }

    #[test]
    fn overrides_replace_only_their_parameter() {
        let p = protocol_of(&[
            "humos",
            "eval",
            "--protocol",
            "exact",
            "--fps",
            "30",
            "--mass-kg",
            "80",
            "--gravity",
            "9.81",
            "--pressure-alpha",
            "50",
            "--pressure-gamma",
            "10",
            "--pressure-points",
            "500",
            "--seed",
            "7",
            "a.npz",
        ]);
        let want = Protocol {
            eval_fps: Some(30.0),
            mass_kg: 80.0,
            gravity_m_s2: 9.81,
            pressure_alpha: 50.0,
            pressure_gamma: 10.0,
            pressure_points: 500,
            pressure_seed: 7,
            ..Protocol::exact()
        };
        assert_eq!(p, want);
        assert_eq!(p.name, "exact");
    }

    #[test]
    fn an_unknown_protocol_is_a_usage_error_naming_it() {
        let err = Cli::try_parse_from(["humos", "eval", "--protocol", "physdif", "a.npz"])
            .expect_err("unknown protocol");
        assert_eq!(err.exit_code(), 2);
        let text = err.to_string();
        assert!(text.contains("physdif"), "{text}");
        assert!(text.contains("humos") && text.contains("exact"), "{text}");
    }
}
