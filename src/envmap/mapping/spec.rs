//! [`MapSpec`]: a mapping with its frame field, and its spec string
//! `MAPPING[/KEY=VALUE…][:FIELD]` (parsing and the canonical `Display`).

use core::fmt;

use super::{travel, Camera, Dir, Mapping, MappingError};
use crate::frame_field::{FrameField, ParseFrameFieldError};

/// A mapping together with the frame field its Stokes vectors are written in; spec string
/// `MAPPING[/KEY=VALUE…][:FIELD]` (see [`MapSpec::parse`]).
///
/// ```
/// use s2l2::envmap::mapping::MapSpec;
/// use s2l2::FrameField;
/// let s: MapSpec = "perspective/forward=0,1,0/fov=60:duff".parse().unwrap();
/// assert_eq!(s.field, FrameField::Duff);
/// // Display writes the canonical spec, which parses back to the same spec.
/// assert_eq!(s.to_string(), "perspective/forward=0,1,0/up=0,0,1/fov=60:duff");
/// assert_eq!(MapSpec::parse(&s.to_string()), Ok(s));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MapSpec {
    /// The mapping.
    pub mapping: Mapping,
    /// The frame field (of the travel direction ω = −d).
    pub field: FrameField,
}

impl MapSpec {
    /// The mapping in its standard frame field.
    ///
    /// ```
    /// use s2l2::envmap::mapping::{MapSpec, Mapping};
    /// let ball = MapSpec::standard(Mapping::MirrorBall);
    /// assert_eq!(ball.field, Mapping::MirrorBall.standard_field());
    /// // At the ball's centre (d = −ẑ, travel ω = +ẑ) the geodesic frame is the global frame.
    /// let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    /// assert_eq!(ball.frame([0.0, 0.0, -1.0]), id);
    /// ```
    #[must_use]
    pub fn standard(mapping: Mapping) -> Self {
        Self {
            mapping,
            field: mapping.standard_field(),
        }
    }

    /// The Stokes frame columns `[x̂, ŷ, ω]` of the texel at viewing direction `d`:
    /// `field.columns(−d)`.
    ///
    /// ```
    /// use s2l2::envmap::mapping::{Camera, MapSpec, Mapping};
    /// // A perspective image in its standard field: at the centre x̂ is the image's right
    /// // (forward × up), ŷ its up, and the third axis the travel direction −forward.
    /// let cam = Camera { forward: [1.0, 0.0, 0.0], up: [0.0, 0.0, 1.0], fov_deg: 90.0 };
    /// let f = MapSpec::standard(Mapping::Perspective(cam)).frame([1.0, 0.0, 0.0]);
    /// assert_eq!(f, [[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]]);
    /// ```
    #[must_use]
    pub fn frame(&self, d: Dir) -> [Dir; 3] {
        self.field.columns(travel(d))
    }

    /// Parses `MAPPING[/KEY=VALUE…][:FIELD]`.
    ///
    /// - MAPPING: `equirect`, `perspective`, `cube`, `cross`, `mirrorball`, `octahedral`,
    ///   `hemispheres`. Perspective keys: `forward=X,Y,Z` (default `1,0,0`), `up=X,Y,Z`
    ///   (default `0,0,1`), `fov=DEGREES` (default 90, horizontal).
    /// - FIELD (default: the mapping's standard field): `theta_phi`, `phi_theta`,
    ///   `geodesic`, `duff`, `cubemap`, `perspective` (up: the camera's up′ for a perspective
    ///   mapping, else +z) or `perspective=X,Y,Z` (kebab-case aliases such as `theta-phi` are accepted).
    ///
    /// ```
    /// use s2l2::envmap::mapping::{MapSpec, Mapping, MappingError};
    /// use s2l2::FrameField;
    /// let s = MapSpec::parse("equirect:phi_theta").unwrap();
    /// assert_eq!((s.mapping, s.field), (Mapping::Equirect, FrameField::PhiTheta));
    /// assert_eq!(MapSpec::parse("cube").unwrap().field, FrameField::CubeMap); // standard
    /// for bad in ["equirect/fov=60", "cube:nope", "perspective/fov=x", "perspective/up=1,0"] {
    ///     assert!(matches!(MapSpec::parse(bad), Err(MappingError::Spec(_))), "{bad}");
    /// }
    /// let parallel = MapSpec::parse("perspective/up=2,0,0"); // up along the default forward
    /// assert!(matches!(parallel, Err(MappingError::Camera(_))));
    /// ```
    pub fn parse(spec: &str) -> Result<Self, MappingError> {
        let err = |m: String| Err(MappingError::Spec(m));
        let (map_part, field_part) = match spec.split_once(':') {
            Some((a, b)) => (a, Some(b)),
            None => (spec, None),
        };
        let mut parts = map_part.split('/');
        let name = parts.next().unwrap_or("");
        let keys: Vec<&str> = parts.collect();
        let mapping = match name {
            "equirect" => Mapping::Equirect,
            "cube" => Mapping::CubeMap,
            "cross" => Mapping::Cross,
            "mirrorball" => Mapping::MirrorBall,
            "octahedral" => Mapping::Octahedral,
            "hemispheres" => Mapping::Hemispheres,
            "perspective" => {
                let mut c = Camera {
                    forward: [1.0, 0.0, 0.0],
                    up: [0.0, 0.0, 1.0],
                    fov_deg: 90.0,
                };
                for kv in &keys {
                    let Some((k, v)) = kv.split_once('=') else {
                        return err(format!("perspective option {kv:?} is not KEY=VALUE"));
                    };
                    match k {
                        "forward" => c.forward = parse_vec(v)?,
                        "up" => c.up = parse_vec(v)?,
                        "fov" => {
                            c.fov_deg = v.parse().map_err(|_| {
                                MappingError::Spec(format!("fov {v:?} is not a number"))
                            })?
                        }
                        _ => {
                            return err(format!(
                                "unknown perspective option {k:?} (expected forward, up, fov)"
                            ))
                        }
                    }
                }
                c.check()?;
                Mapping::Perspective(c)
            }
            other => {
                return err(format!(
                    "unknown mapping {other:?} (expected equirect, perspective, cube, \
                     cross, mirrorball, octahedral or hemispheres)"
                ))
            }
        };
        if !keys.is_empty() && !matches!(mapping, Mapping::Perspective(_)) {
            return err(format!("mapping {name} takes no options"));
        }
        let field = match field_part {
            None => mapping.standard_field(),
            Some(f) => parse_field(f, &mapping)?,
        };
        Ok(Self { mapping, field })
    }
}

fn parse_vec(v: &str) -> Result<Dir, MappingError> {
    let parts: Vec<&str> = v.split(',').collect();
    let bad = || MappingError::Spec(format!("{v:?} is not a vector X,Y,Z"));
    if parts.len() != 3 {
        return Err(bad());
    }
    let mut out: Dir = [0.0; 3];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = p.trim().parse().map_err(|_| bad())?;
        if !o.is_finite() {
            return Err(bad());
        }
    }
    Ok(out)
}

/// A spec's FIELD: [`FrameField`]'s names (its `FromStr`), except that a bare
/// `perspective` on a perspective mapping takes the camera's up′.
fn parse_field(f: &str, mapping: &Mapping) -> Result<FrameField, MappingError> {
    match (f, mapping) {
        ("perspective", Mapping::Perspective(c)) => Ok(FrameField::Perspective { up: c.true_up() }),
        _ => f
            .parse()
            .map_err(|e: ParseFrameFieldError| MappingError::Spec(format!("{f:?}: {e}"))),
    }
}

fn fmt_vec(v: Dir) -> String {
    format!("{},{},{}", v[0], v[1], v[2])
}

impl fmt::Display for MapSpec {
    /// The canonical spec: every perspective option and the field written out, so that
    /// `MapSpec::parse(&s.to_string()) == Ok(s)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.mapping.name())?;
        if let Mapping::Perspective(c) = &self.mapping {
            write!(
                f,
                "/forward={}/up={}/fov={}",
                fmt_vec(c.forward),
                fmt_vec(c.up),
                c.fov_deg
            )?;
        }
        // FrameField's Display (`perspective=X,Y,Z` with its up vector).
        let field = self.field;
        write!(f, ":{field}")
    }
}

impl core::str::FromStr for MapSpec {
    type Err = MappingError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse(s)
    }
}
