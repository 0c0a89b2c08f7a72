//! BVH motion capture (FORMATS.md "BVH motion capture"): the HIERARCHY
//! (ROOT / JOINT / End Site, OFFSET, CHANNELS in any order and number per
//! joint) and the MOTION block (`Frames:`, `Frame Time:`, one line of
//! whitespace-separated numbers per frame).
//!
//! Two layers:
//! - [`parse`] / [`load`] give a [`BvhClip`]: the file as it is (its units,
//!   its axes, every frame), with [`BvhClip::pose`] (local transforms) and
//!   [`BvhClip::world_transforms`].
//! - [`SkeletalClip`] ([`load_skeletal`]) puts a clip into the canonical
//!   frame, z up and metres, picks the unit scale, and drops a leading
//!   T-pose frame. This is what drives a body (retargeting, `bvh_motion`).
//!
//! Conventions read here (those of the CMU conversions and of most tools):
//! - Rotation channels are degrees, composed in the order listed,
//!   intrinsically: `CHANNELS 3 Zrotation Yrotation Xrotation` means
//!   `R = Rz * Ry * Rx`, so `parent_from_joint = T * R`.
//! - Position channels *replace* the matching component of the joint's
//!   OFFSET (the CMU root has OFFSET 0 and carries its position in
//!   channels); components without a channel keep the OFFSET's.
//! - Keywords are case-insensitive, tokens are separated by any whitespace,
//!   lines end in LF or CRLF. A joint name is the rest of its line (names
//!   with spaces survive). Each frame is one line; a frame line with the
//!   wrong number of values, fewer frame lines than `Frames:` declares, or
//!   extra lines after them are errors, never silently padded or cut.
//!
//! ## Units (the rule [`SkeletalClip`] applies)
//! CMU clips are in the ASF unit, `x 0.056444` = metres ([`CMU_UNITS_TO_METRES`]).
//! The scale is checked against the *rest skeleton* (OFFSETs only): its hips
//! (the first root) stand `h` file units above its lowest joint or end site.
//! If `h x 0.056444` is a plausible human hip height, 0.6 to 1.3 m, that
//! scale is used. Otherwise the clip is read in whichever of metres,
//! decimetres, centimetres, millimetres or inches puts the hips closest to
//! 0.9 m (smallest |ln(h s / 0.9)|), and a note says so. An explicit
//! [`BvhOptions::units_to_metres`] is always obeyed.
//!
//! ## T-pose (frame 0 of the CMU conversions)
//! With `skip_tpose: None` frame 0 is taken for an added T-pose when its
//! joints' local rotations jump away from frame 1's: the mean over joints
//! with rotation channels of the angle between the two frames' rotations is
//! at least [`TPOSE_MIN_MEAN_CHANGE_DEG`] (10 degrees) *and* at least
//! [`TPOSE_MIN_CHANGE_RATIO`] (5) times the same mean between frames 1 and
//! 2. Captured motion moves about a degree per joint per frame or less on
//! average (the five CMU clips here, 120 fps: 0.07 to 1.4 degrees from frame
//! 1 to 2), while their added T-pose is 17 to 28 degrees from frame 1 (at
//! least 20 times the next change): the ratio keeps a fast, coarsely sampled
//! motion (a 30 fps run) from passing for a T-pose. A clip of one frame is never skipped;
//! with two frames only the absolute threshold applies.

use std::fmt;
use std::path::Path;

use glam::{DAffine3, DMat3, DQuat, DVec3};
use humos_core::body::{Skeleton, SkeletonError};

use crate::error::{LoadError, LoadErrorKind};
use crate::{LoadOptions, UpAxis};

/// The CMU ASF length unit in metres ("length 0.45" convention): CMU BVH
/// lengths times this are metres.
pub const CMU_UNITS_TO_METRES: f64 = 0.056444;

/// T-pose detection: least mean per-joint rotation change (degrees) between
/// frames 0 and 1 for frame 0 to be a T-pose.
pub const TPOSE_MIN_MEAN_CHANGE_DEG: f64 = 10.0;

/// T-pose detection: least ratio of the frame 0 -> 1 mean rotation change to
/// the frame 1 -> 2 one.
pub const TPOSE_MIN_CHANGE_RATIO: f64 = 5.0;

/// Plausible hip heights (m) for accepting [`CMU_UNITS_TO_METRES`].
const PLAUSIBLE_HIPS_M: std::ops::RangeInclusive<f64> = 0.6..=1.3;

/// The hip height (m) the unit rule aims for when the CMU scale is implausible.
const TYPICAL_HIPS_M: f64 = 0.9;

/// Other length units a BVH may be written in, tried by the unit rule.
const OTHER_UNITS: [(&str, f64); 5] = [
    ("metres", 1.0),
    ("decimetres", 0.1),
    ("centimetres", 0.01),
    ("millimetres", 0.001),
    ("inches", 0.0254),
];

/// One channel of a joint: a translation along or a rotation (degrees) about
/// a file axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Channel {
    /// Translation along x (file units).
    Xposition,
    /// Translation along y (file units).
    Yposition,
    /// Translation along z (file units).
    Zposition,
    /// Rotation about x (degrees).
    Xrotation,
    /// Rotation about y (degrees).
    Yrotation,
    /// Rotation about z (degrees).
    Zrotation,
}

impl Channel {
    /// The channel called `name` (case-insensitive, as in `Xrotation`).
    pub fn from_name(name: &str) -> Option<Self> {
        const ALL: [(&str, Channel); 6] = [
            ("xposition", Channel::Xposition),
            ("yposition", Channel::Yposition),
            ("zposition", Channel::Zposition),
            ("xrotation", Channel::Xrotation),
            ("yrotation", Channel::Yrotation),
            ("zrotation", Channel::Zrotation),
        ];
        ALL.iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, c)| *c)
    }

    /// Whether this is a rotation channel.
    pub fn is_rotation(self) -> bool {
        matches!(
            self,
            Channel::Xrotation | Channel::Yrotation | Channel::Zrotation
        )
    }
}

impl fmt::Display for Channel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

/// One joint of the hierarchy.
#[derive(Debug, Clone, PartialEq)]
pub struct BvhJoint {
    /// The joint's name.
    pub name: String,
    /// Its parent's index (`None` for a ROOT); parents come before children.
    pub parent: Option<usize>,
    /// OFFSET: the joint's origin in its parent's frame (file units and axes).
    pub offset: DVec3,
    /// Its channels, in the order the file lists them (and its values are).
    pub channels: Vec<Channel>,
    /// Index of its first channel within a frame's values.
    pub first_channel: usize,
}

/// An End Site: a bone tip with no channels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BvhEndSite {
    /// The joint it hangs from.
    pub parent: usize,
    /// Its position in the parent's frame (file units and axes).
    pub offset: DVec3,
}

/// Why a BVH text is not a clip. Lines are 1-based; frames 0-based.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BvhError {
    /// The text does not start with `HIERARCHY`.
    #[error("line {line}: expected HIERARCHY, found {found:?}")]
    NoHierarchy {
        /// Where.
        line: usize,
        /// What was there instead.
        found: String,
    },
    /// The hierarchy has no ROOT joint.
    #[error("line {line}: the HIERARCHY has no ROOT joint")]
    NoRoot {
        /// Where the hierarchy ended.
        line: usize,
    },
    /// A token where another was expected.
    #[error("line {line}: expected {expected}, found {found:?}")]
    Unexpected {
        /// Where.
        line: usize,
        /// What the grammar wants here.
        expected: &'static str,
        /// What was there (empty at the end of the hierarchy).
        found: String,
    },
    /// A `{` never closed, or a `}` closing nothing.
    #[error("line {line}: unbalanced braces: {detail}")]
    UnbalancedBraces {
        /// Where the unclosed `{` opened or the stray `}` stands.
        line: usize,
        /// Which.
        detail: String,
    },
    /// A joint without an OFFSET.
    #[error("line {line}: joint {joint:?} has no OFFSET")]
    MissingOffset {
        /// Where the joint starts.
        line: usize,
        /// The joint.
        joint: String,
    },
    /// CHANNELS declares a count other than the number of names given.
    #[error("line {line}: CHANNELS declares {declared} channels but names {found}")]
    BadChannelCount {
        /// Where.
        line: usize,
        /// The declared count.
        declared: usize,
        /// The channel names found.
        found: usize,
    },
    /// A channel name that is none of X/Y/Z position/rotation.
    #[error(
        "line {line}: unknown channel {name:?} (expected Xposition, Yposition, Zposition, \
         Xrotation, Yrotation or Zrotation)"
    )]
    UnknownChannel {
        /// Where.
        line: usize,
        /// The name found.
        name: String,
    },
    /// Text where a (finite) number was expected.
    #[error("line {line}: {field}: {token:?} is not a number")]
    NotANumber {
        /// Where.
        line: usize,
        /// What the number is (`OFFSET`, `Frames`, `frame 12 value 3`, ...).
        field: String,
        /// The text found.
        token: String,
    },
    /// The MOTION section is missing.
    #[error("line {line}: no MOTION section after the HIERARCHY")]
    NoMotion {
        /// The last line.
        line: usize,
    },
    /// MOTION without a `Frames:` line.
    #[error("line {line}: expected \"Frames: <count>\", found {found:?}")]
    MissingFrames {
        /// Where.
        line: usize,
        /// What was there.
        found: String,
    },
    /// `Frames:` without a `Frame Time:` line after it.
    #[error("line {line}: missing \"Frame Time: <seconds>\" (found {found:?})")]
    MissingFrameTime {
        /// Where it was expected.
        line: usize,
        /// What was there (empty at the end of the file).
        found: String,
    },
    /// A frame time that is not positive and finite.
    #[error("line {line}: Frame Time {value} s is not positive")]
    BadFrameTime {
        /// Where.
        line: usize,
        /// The value read (seconds).
        value: f64,
    },
    /// Fewer frame lines than `Frames:` declares.
    #[error(
        "truncated MOTION: the file ends at line {line} after {found} of {declared} frames \
         (frame {found} missing: found 0 values, expected {expected})"
    )]
    MissingFrameLines {
        /// The last line of the file.
        line: usize,
        /// Frame lines found.
        found: usize,
        /// Frames declared.
        declared: usize,
        /// Values one frame should hold.
        expected: usize,
    },
    /// A frame line with too few or too many values.
    #[error(
        "line {line}: {} frame {frame}: found {found} values, expected {expected} (the CHANNELS' total)",
        if found < expected { "truncated MOTION," } else { "too many values in" }
    )]
    FrameValues {
        /// Where.
        line: usize,
        /// The frame (0-based).
        frame: usize,
        /// Values found.
        found: usize,
        /// Values expected.
        expected: usize,
    },
    /// More frame lines than `Frames:` declares.
    #[error("line {line}: more frame lines than the {declared} that Frames: declares")]
    ExtraFrames {
        /// The first extra line.
        line: usize,
        /// Frames declared.
        declared: usize,
    },
    /// The hierarchy is not a valid kinematic tree (cannot happen for a
    /// parsed file; kept so no path panics).
    #[error(transparent)]
    Skeleton(#[from] SkeletonError),
}

/// A parsed BVH file: the hierarchy and every frame's channel values, in the
/// file's own units and axes.
#[derive(Debug, Clone, PartialEq)]
pub struct BvhClip {
    joints: Vec<BvhJoint>,
    end_sites: Vec<BvhEndSite>,
    skeleton: Skeleton,
    frame_time_secs: f64,
    frames: usize,
    channel_count: usize,
    values: Vec<f64>,
}

impl BvhClip {
    /// The joints, parents first (file order).
    pub fn joints(&self) -> &[BvhJoint] {
        &self.joints
    }

    /// The End Sites, in file order.
    pub fn end_sites(&self) -> &[BvhEndSite] {
        &self.end_sites
    }

    /// The kinematic tree (joint names and parents; End Sites are not joints).
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// `Frame Time:` (seconds, > 0).
    pub fn frame_time_secs(&self) -> f64 {
        self.frame_time_secs
    }

    /// Frames per second: `1 / frame_time_secs`, rounded to the nearest
    /// integer when within 0.01 % of it (files print the frame time with few
    /// digits: CMU's `.0083333` is 120 fps).
    pub fn fps(&self) -> f64 {
        let fps = 1.0 / self.frame_time_secs;
        let rounded = fps.round();
        if rounded > 0.0 && ((fps - rounded) / rounded).abs() < 1e-4 {
            rounded
        } else {
            fps
        }
    }

    /// Number of frames.
    pub fn frame_count(&self) -> usize {
        self.frames
    }

    /// Channels per frame (the sum of every joint's CHANNELS count).
    pub fn channel_count(&self) -> usize {
        self.channel_count
    }

    /// All values, frame-major (`frame_count x channel_count`).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// One frame's values (degrees and file units).
    ///
    /// # Panics
    /// If `frame >= frame_count()`.
    pub fn frame_values(&self, frame: usize) -> &[f64] {
        assert!(frame < self.frames, "frame {frame} of {}", self.frames);
        &self.values[frame * self.channel_count..(frame + 1) * self.channel_count]
    }

    /// Local transforms (`parent_from_joint`, file units and axes) of one
    /// frame, one per joint: rotation channels composed in the listed order
    /// (`R = R_first * R_second * R_third`), position channels replacing the
    /// matching OFFSET components.
    ///
    /// # Panics
    /// If `frame >= frame_count()`.
    pub fn pose(&self, frame: usize) -> Vec<DAffine3> {
        let values = self.frame_values(frame);
        self.joints
            .iter()
            .map(|joint| {
                let (translation, rotation) = joint_local(joint, values);
                DAffine3::from_rotation_translation(rotation, translation)
            })
            .collect()
    }

    /// Local rotations of one frame (see [`BvhClip::pose`]).
    ///
    /// # Panics
    /// If `frame >= frame_count()`.
    pub fn local_rotations(&self, frame: usize) -> Vec<DQuat> {
        let values = self.frame_values(frame);
        self.joints
            .iter()
            .map(|joint| joint_local(joint, values).1)
            .collect()
    }

    /// World transforms (`world_from_joint`, file units and axes) of one
    /// frame, by [`Skeleton::forward_kinematics`] of [`BvhClip::pose`].
    ///
    /// # Panics
    /// If `frame >= frame_count()`.
    pub fn world_transforms(&self, frame: usize) -> Vec<DAffine3> {
        self.skeleton.forward_kinematics(&self.pose(frame))
    }

    /// The rest pose's local transforms: every joint at its OFFSET, no
    /// rotation (the skeleton as the HIERARCHY draws it).
    pub fn rest_pose(&self) -> Vec<DAffine3> {
        self.joints
            .iter()
            .map(|j| DAffine3::from_translation(j.offset))
            .collect()
    }

    /// World positions of the End Sites under world transforms `world` (the
    /// same units and frame as `world`'s joints; for [`BvhClip::world_transforms`],
    /// file units and axes).
    ///
    /// # Panics
    /// If `world` has fewer transforms than joints.
    pub fn end_site_positions(&self, world: &[DAffine3]) -> Vec<DVec3> {
        self.end_sites
            .iter()
            .map(|e| world[e.parent].transform_point3(e.offset))
            .collect()
    }

    /// Mean over joints with rotation channels of the angle (degrees)
    /// between their local rotations in frames `a` and `b` (0 when no joint
    /// rotates).
    ///
    /// # Panics
    /// If a frame is out of range.
    pub fn mean_rotation_change_deg(&self, a: usize, b: usize) -> f64 {
        let (ra, rb) = (self.local_rotations(a), self.local_rotations(b));
        let mut total = 0.0;
        let mut count = 0usize;
        for (j, joint) in self.joints.iter().enumerate() {
            if joint.channels.iter().any(|c| c.is_rotation()) {
                total += ra[j].angle_between(rb[j]).to_degrees();
                count += 1;
            }
        }
        if count == 0 {
            0.0
        } else {
            total / count as f64
        }
    }
}

fn joint_local(joint: &BvhJoint, values: &[f64]) -> (DVec3, DQuat) {
    let mut translation = joint.offset;
    let mut rotation = DQuat::IDENTITY;
    let own = &values[joint.first_channel..joint.first_channel + joint.channels.len()];
    for (channel, &v) in joint.channels.iter().zip(own) {
        match channel {
            Channel::Xposition => translation.x = v,
            Channel::Yposition => translation.y = v,
            Channel::Zposition => translation.z = v,
            Channel::Xrotation => rotation *= DQuat::from_rotation_x(v.to_radians()),
            Channel::Yrotation => rotation *= DQuat::from_rotation_y(v.to_radians()),
            Channel::Zrotation => rotation *= DQuat::from_rotation_z(v.to_radians()),
        }
    }
    (translation, rotation.normalize())
}

// ---------------------------------------------------------------- parsing

#[derive(Debug, Clone, Copy)]
struct Token<'a> {
    text: &'a str,
    line: usize,
    /// Whether this is the first token on its line.
    starts_line: bool,
}

struct Hierarchy<'a> {
    tokens: Vec<Token<'a>>,
    pos: usize,
    /// The line after the hierarchy (MOTION's, or the last line).
    end_line: usize,
    joints: Vec<BvhJoint>,
    end_sites: Vec<BvhEndSite>,
    channel_count: usize,
}

fn is(token: Option<Token<'_>>, keyword: &str) -> bool {
    token.is_some_and(|t| t.text.eq_ignore_ascii_case(keyword))
}

fn number(token: &str, line: usize, field: impl FnOnce() -> String) -> Result<f64, BvhError> {
    match token.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(BvhError::NotANumber {
            line,
            field: field(),
            token: token.into(),
        }),
    }
}

impl<'a> Hierarchy<'a> {
    fn peek(&self) -> Option<Token<'a>> {
        self.tokens.get(self.pos).copied()
    }

    fn next(&mut self) -> Option<Token<'a>> {
        let t = self.peek();
        self.pos += usize::from(t.is_some());
        t
    }

    fn found(&self) -> (usize, String) {
        match self.peek() {
            Some(t) => (t.line, t.text.to_string()),
            None => (self.end_line, String::new()),
        }
    }

    fn unexpected(&self, expected: &'static str) -> BvhError {
        let (line, found) = self.found();
        BvhError::Unexpected {
            line,
            expected,
            found,
        }
    }

    /// Consumes `keyword` (case-insensitive) or reports what stands there.
    fn expect_keyword(&mut self, keyword: &str, expected: &'static str) -> Result<(), BvhError> {
        if is(self.peek(), keyword) {
            self.pos += 1;
            Ok(())
        } else {
            Err(self.unexpected(expected))
        }
    }

    fn open_brace(&mut self) -> Result<usize, BvhError> {
        if is(self.peek(), "{") {
            Ok(self.next().map_or(self.end_line, |t| t.line))
        } else {
            Err(self.unexpected("{"))
        }
    }

    fn offset(&mut self) -> Result<DVec3, BvhError> {
        let mut xyz = [0.0; 3];
        for v in &mut xyz {
            match self.peek() {
                Some(t) if t.text != "{" && t.text != "}" => {
                    self.pos += 1;
                    *v = number(t.text, t.line, || "OFFSET".into())?;
                }
                _ => return Err(self.unexpected("three OFFSET numbers")),
            }
        }
        Ok(DVec3::from_array(xyz))
    }

    fn channels(&mut self, line: usize) -> Result<Vec<Channel>, BvhError> {
        let count = match self.next() {
            Some(t) => match t.text.parse::<usize>() {
                Ok(n) => n,
                Err(_) => {
                    return Err(BvhError::NotANumber {
                        line: t.line,
                        field: "CHANNELS count".into(),
                        token: t.text.into(),
                    });
                }
            },
            None => return Err(self.unexpected("a CHANNELS count")),
        };
        // Names are the tokens on the CHANNELS line (a writer that wraps
        // them onto further lines is followed while the tokens are channel
        // names), so a count that disagrees with the names is reported as
        // such instead of as a strange "channel" `JOINT`.
        let mut channels = Vec::with_capacity(count);
        while let Some(t) = self.peek() {
            let same_line = t.line == line;
            match Channel::from_name(t.text) {
                Some(c) if same_line || channels.len() < count => {
                    channels.push(c);
                    self.pos += 1;
                }
                None if same_line && t.text != "{" && t.text != "}" => {
                    return Err(BvhError::UnknownChannel {
                        line: t.line,
                        name: t.text.into(),
                    });
                }
                _ => break,
            }
        }
        if channels.len() != count {
            return Err(BvhError::BadChannelCount {
                line,
                declared: count,
                found: channels.len(),
            });
        }
        Ok(channels)
    }

    /// The name: every token on the ROOT/JOINT line after the keyword, up
    /// to a `{`.
    fn name(&mut self, line: usize) -> Result<String, BvhError> {
        let mut parts = Vec::new();
        while let Some(t) = self.peek() {
            if t.line != line || t.text == "{" {
                break;
            }
            parts.push(t.text);
            self.pos += 1;
        }
        if parts.is_empty() {
            return Err(self.unexpected("a joint name"));
        }
        Ok(parts.join(" "))
    }

    fn joint(&mut self, parent: Option<usize>, keyword_line: usize) -> Result<(), BvhError> {
        let name = self.name(keyword_line)?;
        let open = self.open_brace()?;
        let index = self.joints.len();
        self.joints.push(BvhJoint {
            name: name.clone(),
            parent,
            offset: DVec3::ZERO,
            channels: Vec::new(),
            first_channel: self.channel_count,
        });
        let mut has_offset = false;
        loop {
            let Some(t) = self.next() else {
                return Err(BvhError::UnbalancedBraces {
                    line: open,
                    detail: format!(
                        "the {{ of joint {name:?} is not closed before line {}",
                        self.end_line
                    ),
                });
            };
            let keyword = t.text.to_ascii_uppercase();
            match keyword.as_str() {
                "OFFSET" => {
                    self.joints[index].offset = self.offset()?;
                    has_offset = true;
                }
                "CHANNELS" => {
                    let channels = self.channels(t.line)?;
                    self.joints[index].first_channel = self.channel_count;
                    self.channel_count += channels.len();
                    self.joints[index].channels = channels;
                }
                "JOINT" => self.joint(Some(index), t.line)?,
                "END" => {
                    self.expect_keyword("Site", "End Site")?;
                    let open_site = self.open_brace()?;
                    self.expect_keyword("OFFSET", "OFFSET of the End Site")?;
                    let offset = self.offset()?;
                    match self.peek() {
                        Some(t) if t.text == "}" => self.pos += 1,
                        Some(_) => return Err(self.unexpected("} closing the End Site")),
                        None => {
                            return Err(BvhError::UnbalancedBraces {
                                line: open_site,
                                detail: format!("the {{ of an End Site of {name:?} is not closed"),
                            });
                        }
                    }
                    self.end_sites.push(BvhEndSite {
                        parent: index,
                        offset,
                    });
                }
                "}" => break,
                _ => {
                    self.pos -= 1;
                    return Err(self.unexpected("OFFSET, CHANNELS, JOINT, End Site or }"));
                }
            }
        }
        if !has_offset {
            return Err(BvhError::MissingOffset {
                line: keyword_line,
                joint: name,
            });
        }
        Ok(())
    }
}

/// Splits one line into tokens, with `{` and `}` tokens of their own.
fn tokenize_line<'a>(text: &'a str, line: usize, out: &mut Vec<Token<'a>>) {
    let mut starts_line = true;
    for word in text.split_whitespace() {
        let mut rest = word;
        while !rest.is_empty() {
            let cut = rest.find(['{', '}']).unwrap_or(rest.len());
            let (piece, tail) = if cut == 0 {
                rest.split_at(1)
            } else {
                rest.split_at(cut)
            };
            out.push(Token {
                text: piece,
                line,
                starts_line,
            });
            starts_line = false;
            rest = tail;
        }
    }
}

/// Parses BVH text (LF or CRLF line ends).
///
/// ```
/// let text = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition \
///             Zposition Zrotation Yrotation Xrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\n\
///             MOTION\nFrames: 1\nFrame Time: 0.5\n1 2 3 90 0 0\n";
/// let clip = humos_io::bvh::parse(text).unwrap();
/// assert_eq!(clip.fps(), 2.0);
/// let world = clip.world_transforms(0);
/// // 90 degrees about z turns the end site's +y offset into -x.
/// let tip = clip.end_site_positions(&world)[0];
/// assert!((tip - glam::DVec3::new(0.0, 2.0, 3.0)).length() < 1e-12);
/// ```
///
/// # Errors
/// Any [`BvhError`]: the grammar, channel counts and names, numbers, the
/// frame time, braces, and frames shorter or fewer than declared; each names
/// its line (and frame).
pub fn parse(text: &str) -> Result<BvhClip, BvhError> {
    let lines: Vec<&str> = text
        .split('\n')
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .collect();
    // Tokenize the hierarchy, up to the MOTION keyword at the start of a line.
    let mut tokens = Vec::new();
    let mut motion_line = None;
    for (i, line) in lines.iter().enumerate() {
        let first = tokens.len();
        tokenize_line(line, i + 1, &mut tokens);
        if let Some(t) = tokens.get(first)
            && t.text.eq_ignore_ascii_case("MOTION")
        {
            if let Some(extra) = tokens.get(first + 1) {
                return Err(BvhError::Unexpected {
                    line: i + 1,
                    expected: "nothing after MOTION on its line",
                    found: extra.text.into(),
                });
            }
            tokens.truncate(first);
            motion_line = Some(i);
            break;
        }
    }
    let last_line = lines.len();
    let mut h = Hierarchy {
        tokens,
        pos: 0,
        end_line: motion_line.map_or(last_line, |i| i + 1),
        joints: Vec::new(),
        end_sites: Vec::new(),
        channel_count: 0,
    };
    match h.next() {
        Some(t) if t.text.eq_ignore_ascii_case("HIERARCHY") => {}
        Some(t) => {
            return Err(BvhError::NoHierarchy {
                line: t.line,
                found: t.text.into(),
            });
        }
        None => {
            return Err(BvhError::NoHierarchy {
                line: h.end_line,
                found: String::new(),
            });
        }
    }
    while let Some(t) = h.next() {
        if t.text.eq_ignore_ascii_case("ROOT") {
            h.joint(None, t.line)?;
        } else if t.text == "}" {
            return Err(BvhError::UnbalancedBraces {
                line: t.line,
                detail: "this } closes nothing".into(),
            });
        } else {
            h.pos -= 1;
            return Err(h.unexpected(if t.starts_line {
                "ROOT or MOTION"
            } else {
                "the end of the line"
            }));
        }
    }
    if h.joints.is_empty() {
        return Err(BvhError::NoRoot { line: h.end_line });
    }
    let Some(motion_line) = motion_line else {
        return Err(BvhError::NoMotion { line: last_line });
    };
    let skeleton = Skeleton::new(
        h.joints.iter().map(|j| j.name.clone()).collect(),
        h.joints.iter().map(|j| j.parent).collect(),
    )?;
    let channel_count = h.channel_count;

    // MOTION: line-based.
    let mut rest = lines
        .iter()
        .enumerate()
        .skip(motion_line + 1)
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty());
    let (frames_line, frames_text) = rest.next().unwrap_or((last_line, ""));
    let frames = match header_value(frames_text, &["frames"]) {
        Some(v) => v.parse::<usize>().map_err(|_| BvhError::NotANumber {
            line: frames_line,
            field: "Frames".into(),
            token: v.into(),
        })?,
        None => {
            return Err(BvhError::MissingFrames {
                line: frames_line,
                found: frames_text.into(),
            });
        }
    };
    let (time_line, time_text) = rest.next().unwrap_or((last_line, ""));
    let frame_time_secs = match header_value(time_text, &["frame", "time"]) {
        Some(v) => number(v, time_line, || "Frame Time".into())?,
        None => {
            return Err(BvhError::MissingFrameTime {
                line: time_line,
                found: time_text.chars().take(40).collect(),
            });
        }
    };
    if frame_time_secs <= 0.0 {
        return Err(BvhError::BadFrameTime {
            line: time_line,
            value: frame_time_secs,
        });
    }
    // Capacity from the lines present, not the declared count, so a bogus
    // "Frames: 10^12" is an error below rather than an allocation failure.
    let mut values = Vec::with_capacity(
        frames
            .min(last_line.saturating_sub(time_line))
            .saturating_mul(channel_count),
    );
    if channel_count > 0 {
        for frame in 0..frames {
            let Some((line, text)) = rest.next() else {
                return Err(BvhError::MissingFrameLines {
                    line: last_line,
                    found: frame,
                    declared: frames,
                    expected: channel_count,
                });
            };
            let before = values.len();
            for (k, token) in text.split_whitespace().enumerate() {
                values.push(number(token, line, || format!("frame {frame} value {k}"))?);
            }
            let found = values.len() - before;
            if found != channel_count {
                return Err(BvhError::FrameValues {
                    line,
                    frame,
                    found,
                    expected: channel_count,
                });
            }
        }
    }
    if let Some((line, _)) = rest.next() {
        return Err(BvhError::ExtraFrames {
            line,
            declared: frames,
        });
    }
    Ok(BvhClip {
        joints: h.joints,
        end_sites: h.end_sites,
        skeleton,
        frame_time_secs,
        frames,
        channel_count,
        values,
    })
}

/// The value of a header line such as `Frames: 12` or `Frame Time: 0.01`
/// (keywords case-insensitive, any whitespace, the colon optional).
fn header_value<'a>(line: &'a str, keywords: &[&str]) -> Option<&'a str> {
    let mut rest = line;
    for keyword in keywords {
        rest = rest.trim_start();
        let head = rest.get(..keyword.len())?;
        if !head.eq_ignore_ascii_case(keyword) {
            return None;
        }
        rest = &rest[keyword.len()..];
    }
    let rest = rest.trim_start();
    let rest = rest.strip_prefix(':').unwrap_or(rest).trim();
    // What is left is the one value token (a number or not, for the caller).
    (!rest.is_empty() && !rest.contains(char::is_whitespace)).then_some(rest)
}

/// Reads and parses a BVH file.
///
/// # Errors
/// An unreadable file, or a [`BvhError`] wrapped as a malformed-BVH
/// [`LoadError`] naming the file (and the line or frame).
pub fn load(path: &Path) -> Result<BvhClip, LoadError> {
    let text = std::fs::read_to_string(path).map_err(|e| LoadError::new(path, e.into()))?;
    parse(&text).map_err(|e| LoadError::new(path, malformed(e)))
}

fn malformed(e: BvhError) -> LoadErrorKind {
    LoadErrorKind::Malformed {
        format: "BVH",
        detail: e.to_string(),
    }
}

// ------------------------------------------------------ canonical frame

/// How to put a clip into the canonical frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BvhOptions {
    /// File units to metres; `None` applies the unit rule of the module docs.
    pub units_to_metres: Option<f64>,
    /// The file's up axis; `None` is y (the BVH convention).
    pub up: Option<UpAxis>,
    /// Whether frame 0 is a T-pose to drop: `None` detects it (module docs),
    /// `Some(true)` always drops frame 0, `Some(false)` never.
    pub skip_tpose: Option<bool>,
}

impl From<&LoadOptions> for BvhOptions {
    fn from(options: &LoadOptions) -> Self {
        Self {
            units_to_metres: None,
            up: options.up,
            skip_tpose: options.skip_tpose,
        }
    }
}

/// A clip in the canonical frame: z up, metres, with the leading T-pose (if
/// any) set apart as the reference pose.
///
/// World transforms here are the file's, carried into the canonical world:
/// `world_from_joint' = (C R, s C p)` for a file transform `(R, p)`, with `C`
/// the y-up to z-up rotation ((x, y, z) -> (x, -z, y)) and `s` the unit
/// scale, so a joint-local point in metres maps to the canonical world.
/// Joint axes are the file's joint axes (rotated by `C`), not re-oriented.
#[derive(Debug, Clone)]
pub struct SkeletalClip {
    clip: BvhClip,
    units_to_metres: f64,
    up: UpAxis,
    tpose_skipped: bool,
    tpose_change_deg: [f64; 2],
    reference_world: Vec<DAffine3>,
    hips_height_m: f64,
    stature_m: f64,
    notes: Vec<String>,
}

impl SkeletalClip {
    /// Puts a parsed clip into the canonical frame (see [`BvhOptions`] and
    /// the module docs for the unit and T-pose rules).
    ///
    /// # Errors
    /// A clip without frames (or with only a dropped T-pose), or an explicit
    /// scale that is not positive and finite; [`LoadErrorKind::BadField`].
    pub fn new(clip: BvhClip, options: &BvhOptions) -> Result<Self, LoadErrorKind> {
        let up = options.up.unwrap_or(UpAxis::Y);
        let frames = clip.frame_count();
        if frames == 0 {
            return Err(LoadErrorKind::BadField {
                field: "Frames".into(),
                problem: "is 0, expected at least one frame".into(),
            });
        }
        let mut notes = Vec::new();

        // Units: the rest skeleton's hip height in file units.
        let rest_unit = canonical_world(&clip, &clip.rest_pose(), up, 1.0);
        let rest_hips_units = hips_above_lowest(&clip, &rest_unit, 1.0);
        let units_to_metres = match options.units_to_metres {
            Some(s) if !(s.is_finite() && s > 0.0) => {
                return Err(LoadErrorKind::BadField {
                    field: "units_to_metres".into(),
                    problem: format!("is {s}, expected a positive scale"),
                });
            }
            Some(s) => s,
            None => {
                let (s, note) = choose_units(rest_hips_units);
                notes.extend(note);
                s
            }
        };

        // T-pose.
        let change = [
            if frames >= 2 {
                clip.mean_rotation_change_deg(0, 1)
            } else {
                0.0
            },
            if frames >= 3 {
                clip.mean_rotation_change_deg(1, 2)
            } else {
                0.0
            },
        ];
        let looks_like_tpose = frames >= 2
            && change[0] >= TPOSE_MIN_MEAN_CHANGE_DEG
            && (frames < 3 || change[0] >= TPOSE_MIN_CHANGE_RATIO * change[1]);
        let tpose_skipped = match options.skip_tpose {
            Some(skip) => skip,
            None => looks_like_tpose,
        };
        if tpose_skipped && frames < 2 {
            return Err(LoadErrorKind::BadField {
                field: "Frames".into(),
                problem: "is 1 and that frame is the T-pose to skip; no motion is left".into(),
            });
        }
        if tpose_skipped {
            notes.push(format!(
                "frame 0 {} as a T-pose (mean joint rotation change to frame 1: {:.1} deg, \
                 frame 1 to 2: {:.2} deg); the motion starts at frame 1",
                if options.skip_tpose.is_some() {
                    "dropped as asked"
                } else {
                    "detected and dropped"
                },
                change[0],
                change[1]
            ));
        }

        let reference_local = if tpose_skipped {
            clip.pose(0)
        } else {
            clip.rest_pose()
        };
        let reference_world = canonical_world(&clip, &reference_local, up, units_to_metres);
        let hips_height_m = hips_above_lowest(&clip, &reference_world, units_to_metres);
        let stature_m = extent_z(&clip, &reference_world, units_to_metres);
        notes.push(format!(
            "{} pose: hips {hips_height_m:.3} m above the lowest joint or end site, \
             {stature_m:.3} m tall (units x {units_to_metres})",
            if tpose_skipped { "T" } else { "rest" }
        ));
        Ok(Self {
            clip,
            units_to_metres,
            up,
            tpose_skipped,
            tpose_change_deg: change,
            reference_world,
            hips_height_m,
            stature_m,
            notes,
        })
    }

    /// The clip as parsed (file units and axes, every frame).
    pub fn clip(&self) -> &BvhClip {
        &self.clip
    }

    /// The kinematic tree.
    pub fn skeleton(&self) -> &Skeleton {
        self.clip.skeleton()
    }

    /// File units to metres.
    pub fn units_to_metres(&self) -> f64 {
        self.units_to_metres
    }

    /// The file's up axis (rotated to z at load).
    pub fn up(&self) -> UpAxis {
        self.up
    }

    /// Whether frame 0 was dropped as a T-pose.
    pub fn tpose_skipped(&self) -> bool {
        self.tpose_skipped
    }

    /// The T-pose detection's measurements: the mean joint rotation change
    /// (degrees) from frame 0 to 1 and from frame 1 to 2 (0 where the clip
    /// is too short).
    pub fn tpose_change_deg(&self) -> [f64; 2] {
        self.tpose_change_deg
    }

    /// Frames of motion (without a dropped T-pose).
    pub fn frame_count(&self) -> usize {
        self.clip.frame_count() - self.first_frame()
    }

    /// The clip frame motion frame 0 is.
    pub fn first_frame(&self) -> usize {
        usize::from(self.tpose_skipped)
    }

    /// Frames per second ([`BvhClip::fps`]).
    pub fn fps(&self) -> f64 {
        self.clip.fps()
    }

    /// The reference pose (`world_from_joint`, z up, metres): the T-pose
    /// frame when one was dropped, else the rest skeleton (OFFSETs only,
    /// root at its OFFSET).
    pub fn reference_world(&self) -> &[DAffine3] {
        &self.reference_world
    }

    /// Hips (first root) height above the lowest joint or end site in the
    /// reference pose (m).
    pub fn hips_height_m(&self) -> f64 {
        self.hips_height_m
    }

    /// Height of the reference pose (m): its vertical extent over joints and
    /// end sites (for a T-pose, the stature to the head's end site).
    pub fn stature_m(&self) -> f64 {
        self.stature_m
    }

    /// What the conversion chose (unit scale, T-pose), for the user.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// World transforms (`world_from_joint`, z up, metres) of motion frame
    /// `frame` (clip frame `first_frame() + frame`).
    ///
    /// # Panics
    /// If `frame >= frame_count()`.
    pub fn world_transforms(&self, frame: usize) -> Vec<DAffine3> {
        let local = self.clip.pose(self.first_frame() + frame);
        canonical_world(&self.clip, &local, self.up, self.units_to_metres)
    }

    /// Every motion frame's world transforms, in order.
    pub fn frames(&self) -> impl Iterator<Item = Vec<DAffine3>> + '_ {
        (0..self.frame_count()).map(|f| self.world_transforms(f))
    }

    /// End Site positions (z up, metres) under canonical world transforms
    /// `world` (from [`SkeletalClip::world_transforms`] or
    /// [`SkeletalClip::reference_world`]).
    ///
    /// # Panics
    /// If `world` has fewer transforms than joints.
    pub fn end_site_positions(&self, world: &[DAffine3]) -> Vec<DVec3> {
        end_sites_canonical(&self.clip, world, self.units_to_metres)
    }
}

/// The rotation taking the file's up axis to z.
fn to_z_up(up: UpAxis) -> DMat3 {
    match up {
        UpAxis::Z => DMat3::IDENTITY,
        // (x, y, z) -> (x, -z, y), +90 degrees about x, written exactly.
        UpAxis::Y => DMat3::from_cols(DVec3::X, DVec3::Z, DVec3::NEG_Y),
    }
}

fn canonical_world(clip: &BvhClip, local: &[DAffine3], up: UpAxis, scale: f64) -> Vec<DAffine3> {
    let c = to_z_up(up);
    clip.skeleton()
        .forward_kinematics(local)
        .into_iter()
        .map(|w| DAffine3 {
            matrix3: c * w.matrix3,
            translation: scale * (c * w.translation),
        })
        .collect()
}

fn end_sites_canonical(clip: &BvhClip, world: &[DAffine3], scale: f64) -> Vec<DVec3> {
    clip.end_sites()
        .iter()
        .map(|e| world[e.parent].transform_point3(scale * e.offset))
        .collect()
}

/// Heights (z) of every joint and End Site of canonical `world`.
fn all_heights(clip: &BvhClip, world: &[DAffine3], scale: f64) -> Vec<f64> {
    let sites = end_sites_canonical(clip, world, scale);
    world
        .iter()
        .map(|w| w.translation.z)
        .chain(sites.into_iter().map(|p| p.z))
        .collect()
}

fn hips_above_lowest(clip: &BvhClip, world: &[DAffine3], scale: f64) -> f64 {
    let lowest = all_heights(clip, world, scale)
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    world.first().map_or(0.0, |w| w.translation.z - lowest)
}

fn extent_z(clip: &BvhClip, world: &[DAffine3], scale: f64) -> f64 {
    let (lo, hi) = all_heights(clip, world, scale)
        .into_iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| {
            (lo.min(z), hi.max(z))
        });
    if hi >= lo { hi - lo } else { 0.0 }
}

/// The unit rule of the module docs: the scale for a rest hip height of
/// `hips_units` file units, with a note when it is not the CMU one.
fn choose_units(hips_units: f64) -> (f64, Option<String>) {
    let cmu_m = hips_units * CMU_UNITS_TO_METRES;
    if PLAUSIBLE_HIPS_M.contains(&cmu_m) {
        return (CMU_UNITS_TO_METRES, None);
    }
    if hips_units <= 0.0 || !hips_units.is_finite() {
        return (
            CMU_UNITS_TO_METRES,
            Some(format!(
                "the rest skeleton has no hip height ({hips_units} units); \
                 kept the CMU scale {CMU_UNITS_TO_METRES}"
            )),
        );
    }
    let score = |s: f64| (hips_units * s / TYPICAL_HIPS_M).ln().abs();
    let (unit, s) = OTHER_UNITS
        .iter()
        .copied()
        .min_by(|a, b| score(a.1).total_cmp(&score(b.1)))
        .unwrap_or(("metres", 1.0));
    (
        s,
        Some(format!(
            "at the CMU scale ({CMU_UNITS_TO_METRES}) the hips would stand {cmu_m:.3} m high; \
             reading the file in {unit} (x {s}) puts them at {:.3} m",
            hips_units * s
        )),
    )
}

/// Reads a BVH file into the canonical frame ([`SkeletalClip`]), with the
/// up axis and T-pose choice of `options`.
///
/// # Errors
/// As [`load`], and a clip with no motion frames; the error names the file.
pub fn load_skeletal(path: &Path, options: &LoadOptions) -> Result<SkeletalClip, LoadError> {
    let clip = load(path)?;
    SkeletalClip::new(clip, &BvhOptions::from(options)).map_err(|k| LoadError::new(path, k))
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    const ONE: &str = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n\tJOINT Leg\n\t{\n\t\tOFFSET 0 -10 0\n\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -5 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n0 15 0 0 0 0 0 0 0\n1 15 2 0 90 0 90 0 0\n";

    #[test]
    fn parses_and_poses() {
        let clip = parse(ONE).unwrap();
        assert_eq!(clip.joints().len(), 2);
        assert_eq!(clip.channel_count(), 9);
        assert_eq!(clip.joints()[1].first_channel, 6);
        assert_eq!(clip.fps(), 10.0);
        let world = clip.world_transforms(1);
        // Root at (1, 15, 2) turned 90 deg about y: the leg's -y offset
        // stays -y, so the leg is at (1, 5, 2). The leg turns 90 deg about x
        // (-y to -z), then the root's Ry(90) takes -z to -x: the end site is
        // 5 along -x from the leg.
        assert!((world[1].translation - DVec3::new(1.0, 5.0, 2.0)).length() < 1e-12);
        let tip = clip.end_site_positions(&world)[0];
        assert!((tip - DVec3::new(-4.0, 5.0, 2.0)).length() < 1e-12, "{tip}");
    }

    #[test]
    fn rotation_order_is_intrinsic_in_listed_order() {
        let text = ONE.replace("0 15 0 0 0 0 0 0 0", "0 0 0 30 40 50 0 0 0");
        let clip = parse(&text).unwrap();
        let r = clip.local_rotations(0)[0];
        let want = DQuat::from_rotation_z(30f64.to_radians())
            * DQuat::from_rotation_y(40f64.to_radians())
            * DQuat::from_rotation_x(50f64.to_radians());
        assert!(r.angle_between(want) < 1e-12);
    }

    #[test]
    fn crlf_tabs_and_case() {
        let text = ONE
            .replace('\n', "\r\n")
            .replace("HIERARCHY", "hierarchy")
            .replace("Frame Time:", "FRAME   TIME :")
            .replace("End Site", "end site");
        assert_eq!(parse(&text).unwrap(), parse(ONE).unwrap());
    }

    #[test]
    fn errors_name_lines() {
        let cases: [(String, &str); 8] = [
            (
                ONE.replace("CHANNELS 3 Xrotation", "CHANNELS 4 Xrotation"),
                "line 9: CHANNELS declares 4 channels but names 3",
            ),
            (
                ONE.replace("Yrotation Zrotation", "Yrotation Wrotation"),
                "line 9: unknown channel \"Wrotation\"",
            ),
            (
                ONE.replace("Frame Time: 0.1\n", ""),
                "line 18: missing \"Frame Time",
            ),
            (
                ONE.replace("0.1", "0"),
                "line 18: Frame Time 0 s is not positive",
            ),
            (
                ONE.replace("1 15 2 0 90 0 90 0 0\n", "1 15 2 0 90\n"),
                "line 20: truncated MOTION, frame 1: found 5 values, expected 9",
            ),
            (
                ONE.replace("1 15 2 0 90 0 90 0 0\n", ""),
                "truncated MOTION: the file ends at line 20 after 1 of 2 frames",
            ),
            (
                ONE.replace("1 15 2 0 90", "1 15 x 0 90"),
                "line 20: frame 1 value 2: \"x\" is not a number",
            ),
            (
                ONE.replace("\t}\n}\nMOTION", "\t}\nMOTION"),
                "line 3: unbalanced braces: the { of joint \"Hips\" is not closed",
            ),
        ];
        for (text, want) in cases {
            let err = parse(&text).unwrap_err().to_string();
            assert!(err.starts_with(want), "got {err:?}, want {want:?}");
        }
        assert!(matches!(
            parse("HIERARCHY\nMOTION\nFrames: 0\nFrame Time: 1\n"),
            Err(BvhError::NoRoot { line: 2 })
        ));
        assert!(matches!(
            parse(&ONE.replace("}\nMOTION", "}\n}\nMOTION")),
            Err(BvhError::UnbalancedBraces { line: 16, .. })
        ));
        assert!(matches!(
            parse(&format!("{ONE}1 2 3 4 5 6 7 8 9\n")),
            Err(BvhError::ExtraFrames { line: 21, .. })
        ));
    }

    #[test]
    fn hostile_headers_are_errors_not_crashes() {
        let huge = ONE.replace("Frames: 2", "Frames: 1000000000000");
        assert!(matches!(
            parse(&huge),
            Err(BvhError::MissingFrameLines { found: 2, .. })
        ));
        assert!(matches!(
            parse(&ONE.replace("Frames: 2", "Frames: two")),
            Err(BvhError::NotANumber { line: 17, .. })
        ));
        assert!(matches!(
            parse(&ONE.replace("0.1\n", "inf\n")),
            Err(BvhError::NotANumber { line: 18, .. })
        ));
        assert!(matches!(
            parse(&ONE.replace("0 15 0 0 0 0 0 0 0", "0 15 0 NaN 0 0 0 0 0")),
            Err(BvhError::NotANumber { line: 19, .. })
        ));
        assert!(matches!(
            parse(&ONE.replace("\t\tEnd Site", "\t\tEnd Zone")),
            Err(BvhError::Unexpected { line: 10, .. })
        ));
        assert!(matches!(
            parse(&ONE.replace("\t\t\tOFFSET 0 -5 0\n\t\t}", "\t\t\tOFFSET 0 -5 0 0\n\t\t}")),
            Err(BvhError::Unexpected { line: 12, .. })
        ));
        assert!(matches!(
            parse(&ONE.replace("MOTION", "")),
            Err(BvhError::Unexpected { line: 17, .. })
        ));
        let hierarchy_only = &ONE[..ONE.find("MOTION").unwrap_or(0)];
        assert!(matches!(
            parse(hierarchy_only),
            Err(BvhError::NoMotion { .. })
        ));
        assert!(matches!(
            parse("ROOT Hips"),
            Err(BvhError::NoHierarchy { line: 1, .. })
        ));
    }

    #[test]
    fn unit_rule() {
        assert_eq!(choose_units(15.6).0, CMU_UNITS_TO_METRES);
        assert_eq!(choose_units(0.9).0, 1.0);
        assert_eq!(choose_units(92.0).0, 0.01);
        assert_eq!(choose_units(36.0).0, 0.0254);
        assert_eq!(choose_units(9.0).0, 0.1);
    }

    #[test]
    fn canonical_frame_is_z_up_metres() {
        let clip = parse(ONE).unwrap();
        let c = SkeletalClip::new(
            clip,
            &BvhOptions {
                units_to_metres: Some(0.1),
                skip_tpose: Some(false),
                up: None,
            },
        )
        .unwrap();
        let w = c.world_transforms(0);
        assert!((w[0].translation - DVec3::new(0.0, 0.0, 1.5)).length() < 1e-12);
        assert!((w[1].translation - DVec3::new(0.0, 0.0, 0.5)).length() < 1e-12);
        let tip = c.end_site_positions(&w)[0];
        assert!((tip - DVec3::new(0.0, 0.0, 0.0)).length() < 1e-12);
        // Frame 1: file position (1, 15, 2) -> (1, -2, 15) x 0.1.
        let w = c.world_transforms(1);
        assert!((w[0].translation - DVec3::new(0.1, -0.2, 1.5)).length() < 1e-12);
    }
}
