//! MakeHuman's macro shape blend: how the four [`BodyShape`] parameters
//! (gender, muscle, weight, height, each in [0, 1]) become weights of the
//! macro shape targets of the open default body.
//!
//! # The blend
//!
//! **1. Class weights of one variable.** Each macro variable `v` has
//! piecewise-linear *parts* (MPFB2's `macro.json`, the file MakeHuman's
//! Blender port ships): a part covers `[lowest, highest]` and blends a `low`
//! class into a `high` class,
//!
//! ```text
//! t = (v - lowest) / (highest - lowest),   w_low = 1 - t,   w_high = t
//! ```
//!
//! A value in the small gap between two parts (e.g. muscle 0.499985, or
//! height in (0.49, 0.51)) is clamped to the nearest part's end, so the
//! weights are continuous. The ranges, exactly as `macro.json` gives them:
//!
//! | variable | parts |
//! |---|---|
//! | gender | `[-0.01, 1.01]`: female -> male |
//! | muscle | `[-0.01, 0.49998]`: minmuscle -> averagemuscle; `[0.49999, 1.01]`: averagemuscle -> maxmuscle |
//! | weight | `[-0.01, 0.49998]`: minweight -> averageweight; `[0.49999, 1.01]`: averageweight -> maxweight |
//! | height | `[-0.01, 0.49]`: minheight -> (none); `[0.51, 1.01]`: (none) -> maxheight |
//!
//! So gender 0 is 99.0 % female and 1.0 % male (the `-0.01`/`1.01` margins
//! are MPFB2's), and height 0.5 applies no height target at all.
//!
//! **2. Age** is fixed at *young* (weight 1): the bundled data holds
//! young-adult targets only (MakeHuman's age 0.5, 25 years).
//!
//! **3. A combined target's weight is the product of its classes' weights**,
//! as MakeHuman's macro modifiers combine them:
//!
//! ```text
//! universal-{g}-young-{m}-{w}            : W = w_gender(g) * w_muscle(m) * w_weight(w)
//! {g}-young-{m}-{w}-{h}                  : W = w_gender(g) * w_muscle(m) * w_weight(w) * w_height(h),  h in {minheight, maxheight}
//! {race}-{g}-young                       : W = w_race * w_gender(g),   w_race = 1/3 for african, asian, caucasian
//! ```
//!
//! The ethnic (race) weights are MakeHuman's default, an even third each;
//! the ethnic targets carry the difference between the female and male
//! base shapes (the universal average-muscle average-weight targets are
//! empty). **4. The shaped mesh** is `x = x_base + sum_t W_t * delta_t`.
//!
//! Check against the source: at the average shape (everything 0.5) only the
//! six ethnic targets act, each with 1/6, and the rig's joint positions this
//! gives match the `default_position`s stored in the rig file to about 1 mm.

use super::BodyShape;

/// The gender classes (`female`, `male`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gender {
    /// `female`.
    Female,
    /// `male`.
    Male,
}

/// A three-level class of muscle or weight (`min..`, `average..`, `max..`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// `minmuscle` / `minweight`.
    Min,
    /// `averagemuscle` / `averageweight`.
    Average,
    /// `maxmuscle` / `maxweight`.
    Max,
}

/// The height classes that have targets (`minheight`, `maxheight`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeightClass {
    /// `minheight`.
    Min,
    /// `maxheight`.
    Max,
}

/// Which macro classes a target belongs to, parsed from its MakeHuman name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MacroTargetKind {
    /// `universal-{gender}-young-{muscle}-{weight}`.
    Universal {
        /// Gender class.
        gender: Gender,
        /// Muscle class.
        muscle: Level,
        /// Weight class.
        weight: Level,
    },
    /// `{gender}-young-{muscle}-{weight}-{height}`.
    Height {
        /// Gender class.
        gender: Gender,
        /// Muscle class.
        muscle: Level,
        /// Weight class.
        weight: Level,
        /// Height class.
        height: HeightClass,
    },
    /// `{race}-{gender}-young` (african, asian, caucasian).
    Ethnic {
        /// Gender class.
        gender: Gender,
    },
}

/// The number of ethnic groups MakeHuman blends evenly by default.
const ETHNIC_GROUPS: f64 = 3.0;

/// One piecewise-linear part of a macro variable: `[lowest, highest]`
/// blends class `low` into class `high` (`None`: no target for that end).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MacroPart<C> {
    /// Value at which the `low` class has weight 1.
    pub lowest: f64,
    /// Value at which the `high` class has weight 1.
    pub highest: f64,
    /// The class at `lowest`.
    pub low: Option<C>,
    /// The class at `highest`.
    pub high: Option<C>,
}

/// `macro.json`'s gender part.
pub const GENDER_PARTS: [MacroPart<Gender>; 1] = [MacroPart {
    lowest: -0.01,
    highest: 1.01,
    low: Some(Gender::Female),
    high: Some(Gender::Male),
}];

/// `macro.json`'s muscle and weight parts (the two share their ranges).
pub const LEVEL_PARTS: [MacroPart<Level>; 2] = [
    MacroPart {
        lowest: -0.01,
        highest: 0.49998,
        low: Some(Level::Min),
        high: Some(Level::Average),
    },
    MacroPart {
        lowest: 0.49999,
        highest: 1.01,
        low: Some(Level::Average),
        high: Some(Level::Max),
    },
];

/// `macro.json`'s height parts (no average-height target).
pub const HEIGHT_PARTS: [MacroPart<HeightClass>; 2] = [
    MacroPart {
        lowest: -0.01,
        highest: 0.49,
        low: Some(HeightClass::Min),
        high: None,
    },
    MacroPart {
        lowest: 0.51,
        highest: 1.01,
        low: None,
        high: Some(HeightClass::Max),
    },
];

/// The weight of `class` for value `v` under `parts` (step 1 of the module
/// docs): the part containing `v` (or, in a gap, the nearest one, with `v`
/// clamped to it) interpolates linearly between its two ends.
///
/// ```
/// use humos_core::body::makehuman::{class_weight, Gender, GENDER_PARTS};
/// let male = class_weight(&GENDER_PARTS, 0.5, Gender::Male);
/// assert!((male - 0.5).abs() < 1e-12);
/// // MPFB2's margins: gender 0 is still 1 % male.
/// assert!((class_weight(&GENDER_PARTS, 0.0, Gender::Male) - 0.01 / 1.02).abs() < 1e-12);
/// ```
pub fn class_weight<C: PartialEq + Copy>(parts: &[MacroPart<C>], v: f64, class: C) -> f64 {
    let distance = |p: &MacroPart<C>| {
        if v < p.lowest {
            p.lowest - v
        } else if v > p.highest {
            v - p.highest
        } else {
            0.0
        }
    };
    let Some(part) = parts
        .iter()
        .min_by(|a, b| distance(a).total_cmp(&distance(b)))
    else {
        return 0.0;
    };
    let v = v.clamp(part.lowest, part.highest);
    let t = (v - part.lowest) / (part.highest - part.lowest);
    let mut w = 0.0;
    if part.low == Some(class) {
        w += 1.0 - t;
    }
    if part.high == Some(class) {
        w += t;
    }
    w
}

impl MacroTargetKind {
    /// Parses a MakeHuman macro target name (the file stem without
    /// `.target`), e.g. `universal-female-young-maxmuscle-minweight`,
    /// `male-young-averagemuscle-minweight-maxheight`, `asian-male-young`.
    /// `None` for any other name (other ages, proportions, cup size ...).
    pub fn parse(name: &str) -> Option<Self> {
        let parts: Vec<&str> = name.split('-').collect();
        let gender = |s: &str| match s {
            "female" => Some(Gender::Female),
            "male" => Some(Gender::Male),
            _ => None,
        };
        let level = |s: &str, what: &str| match s.strip_suffix(what)? {
            "min" => Some(Level::Min),
            "average" => Some(Level::Average),
            "max" => Some(Level::Max),
            _ => None,
        };
        match parts[..] {
            ["universal", g, "young", m, w] => Some(Self::Universal {
                gender: gender(g)?,
                muscle: level(m, "muscle")?,
                weight: level(w, "weight")?,
            }),
            [g, "young", m, w, h] => Some(Self::Height {
                gender: gender(g)?,
                muscle: level(m, "muscle")?,
                weight: level(w, "weight")?,
                height: match h {
                    "minheight" => HeightClass::Min,
                    "maxheight" => HeightClass::Max,
                    _ => return None,
                },
            }),
            ["african" | "asian" | "caucasian", g, "young"] => {
                Some(Self::Ethnic { gender: gender(g)? })
            }
            _ => None,
        }
    }

    /// The target's blend weight at `shape` (step 3 of the module docs).
    ///
    /// ```
    /// use humos_core::body::BodyShape;
    /// use humos_core::body::makehuman::MacroTargetKind;
    /// let asian_male = MacroTargetKind::parse("asian-male-young").unwrap();
    /// // Average shape: a third of the ethnic blend times half male.
    /// assert!((asian_male.weight(&BodyShape::default()) - 1.0 / 6.0).abs() < 1e-12);
    /// ```
    pub fn weight(&self, shape: &BodyShape) -> f64 {
        let g = |c| class_weight(&GENDER_PARTS, shape.gender, c);
        let m = |c| class_weight(&LEVEL_PARTS, shape.muscle, c);
        let w = |c| class_weight(&LEVEL_PARTS, shape.weight, c);
        match *self {
            Self::Universal {
                gender,
                muscle,
                weight,
            } => g(gender) * m(muscle) * w(weight),
            Self::Height {
                gender,
                muscle,
                weight,
                height,
            } => {
                g(gender)
                    * m(muscle)
                    * w(weight)
                    * class_weight(&HEIGHT_PARTS, shape.height, height)
            }
            Self::Ethnic { gender } => g(gender) / ETHNIC_GROUPS,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_weights_sum_to_one_and_interpolate() {
        for v in [0.0, 0.1, 0.25, 0.49998, 0.499985, 0.5, 0.7, 1.0] {
            let total: f64 = [Level::Min, Level::Average, Level::Max]
                .iter()
                .map(|&c| class_weight(&LEVEL_PARTS, v, c))
                .sum();
            assert!((total - 1.0).abs() < 1e-12, "v = {v}");
        }
        assert!(class_weight(&LEVEL_PARTS, 0.5, Level::Average) > 0.9999);
        assert!((class_weight(&LEVEL_PARTS, 0.0, Level::Min) - 0.49998 / 0.50998).abs() < 1e-12);
        assert!(class_weight(&LEVEL_PARTS, 1.0, Level::Max) > 0.98);
    }

    #[test]
    fn height_has_no_target_at_the_middle() {
        for c in [HeightClass::Min, HeightClass::Max] {
            assert_eq!(class_weight(&HEIGHT_PARTS, 0.5, c), 0.0);
        }
        assert!((class_weight(&HEIGHT_PARTS, 0.0, HeightClass::Min) - 0.98).abs() < 1e-12);
        assert!((class_weight(&HEIGHT_PARTS, 1.0, HeightClass::Max) - 0.98).abs() < 1e-12);
        assert_eq!(class_weight(&HEIGHT_PARTS, 1.0, HeightClass::Min), 0.0);
    }

    #[test]
    fn names_parse() {
        assert_eq!(
            MacroTargetKind::parse("female-young-minmuscle-maxweight-minheight"),
            Some(MacroTargetKind::Height {
                gender: Gender::Female,
                muscle: Level::Min,
                weight: Level::Max,
                height: HeightClass::Min
            })
        );
        assert_eq!(
            MacroTargetKind::parse("universal-male-old-minmuscle-minweight"),
            None
        );
        assert_eq!(MacroTargetKind::parse("martian-male-young"), None);
    }
}
