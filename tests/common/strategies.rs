//! Proptest strategies shared by the totality suites (`tests/totality.rs`,
//! `tests/totality_envmap.rs`): floats weighted to the hard values, and every frame field.
#![allow(dead_code)]

use proptest::prelude::*;
use s2l2::FrameField;

/// Any float, weighted towards the hard ones.
pub fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => prop::sample::select(vec![
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.0,
            5e-324,
            -5e-324,
            f64::MIN_POSITIVE,
            1e-300,
            1e300,
            f64::MAX,
            f64::MIN,
            1.0,
            -1.0,
            0.5,
            1e15,
            -1e77,
            1e100,
        ]),
        3 => any::<f64>(),
        4 => -4.0..4.0f64,
    ]
}

/// Every frame field; the perspective field with any up vector (NaN, zero, huge included).
pub fn fields() -> impl Strategy<Value = FrameField> {
    prop_oneof![
        Just(FrameField::ThetaPhi),
        Just(FrameField::PhiTheta),
        Just(FrameField::Geodesic),
        Just(FrameField::Duff),
        Just(FrameField::CubeMap),
        prop::array::uniform3(any_f64()).prop_map(|up| FrameField::Perspective { up }),
    ]
}
