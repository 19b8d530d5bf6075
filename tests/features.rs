//! The optional `serde` and `bytemuck` features of `s2l2`: round trips through JSON of every
//! public value type, rejection of malformed Stokes images and maps on deserialization, and
//! the byte views. Run with `cargo test -p s2l2 --features serde,bytemuck --test features`.
#![cfg(any(feature = "serde", feature = "bytemuck"))]

#[cfg(feature = "serde")]
mod serde_features {
    use glam::DQuat;
    use s2l2::envmap::resample::{Filter, Method, Options};
    use s2l2::envmap::sky::Field;
    use s2l2::envmap::{EnvMap, MapSpec, Mapping, StokesImage};
    use s2l2::{sh2, Complex, FrameField};
    use serde::{de::DeserializeOwned, Serialize};

    fn round_trip<T: Serialize + DeserializeOwned + PartialEq + core::fmt::Debug>(v: &T) -> String {
        let json = serde_json::to_string(v).unwrap();
        let back: T = serde_json::from_str(&json)
            .unwrap_or_else(|e| panic!("{json} does not read back: {e}"));
        assert_eq!(&back, v, "{json}");
        json
    }

    fn image_error(json: &str) -> String {
        match serde_json::from_str::<StokesImage>(json) {
            Ok(img) => panic!("{json} was accepted as {img:?}"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn frame_fields_round_trip() {
        for f in [
            FrameField::ThetaPhi,
            FrameField::PhiTheta,
            FrameField::Geodesic,
            FrameField::Duff,
            FrameField::CubeMap,
            FrameField::Perspective {
                up: [0.0, -0.0, 1e-300],
            },
        ] {
            round_trip(&f);
        }
        // The representation is serde's default (externally tagged), stable across versions.
        assert_eq!(
            serde_json::to_string(&FrameField::Duff).unwrap(),
            "\"Duff\""
        );
        assert_eq!(
            serde_json::to_string(&FrameField::Perspective {
                up: [0.0, 1.0, 0.0]
            })
            .unwrap(),
            r#"{"Perspective":{"up":[0.0,1.0,0.0]}}"#
        );
    }

    #[test]
    fn map_specs_round_trip() {
        for spec in [
            "equirect",
            "equirect:duff",
            "cube",
            "mirrorball:geodesic",
            "octahedral:perspective=0,1,0",
            "hemispheres",
            "perspective/forward=0,0,-1/up=0,1,0/fov=45",
            "perspective/forward=1,2,3/fov=120:theta-phi",
        ] {
            let s: MapSpec = spec.parse().unwrap();
            round_trip(&s);
            round_trip(&s.mapping);
            if let Mapping::Perspective(camera) = s.mapping {
                round_trip(&camera);
            }
        }
    }

    #[test]
    fn resample_options_and_fields_round_trip() {
        for method in [Method::S2l2, Method::Naive] {
            for filter in [Filter::Nearest, Filter::Bilinear, Filter::Box] {
                round_trip(&Options {
                    method,
                    filter,
                    threads: 3,
                    box_n: Some(4),
                });
            }
        }
        round_trip(&Options::default());
        for f in [
            Field::Rayleigh {
                sun: [0.0, 0.6, 0.8],
            },
            Field::Uniform { s3: -0.25 },
            Field::Axial {
                axis: [1.0, 0.0, 0.0],
            },
        ] {
            round_trip(&f);
        }
    }

    #[test]
    fn glam_and_num_complex_are_forwarded() {
        let q = DQuat::from_rotation_y(1.2);
        // glam writes its quaternions as [x, y, z, w].
        assert_eq!(
            round_trip(&q),
            format!("[{:?},{:?},{:?},{:?}]", q.x, q.y, q.z, q.w)
        );
        let y: [Complex<f64>; 5] = sh2::quaternion(q);
        let json = round_trip(&y);
        // num-complex writes [re, im].
        assert!(
            json.starts_with(&format!("[[{:?},{:?}]", y[0].re, y[0].im)),
            "{json}"
        );
    }

    #[test]
    fn stokes_images_round_trip_bit_for_bit() {
        let mut data: Vec<f32> = (0..2 * 3 * 3 * 4)
            .map(|i| (i as f32 - 30.0) / 7.0)
            .collect();
        // Hard values JSON can hold: ±0, subnormal, extremes.
        data[0] = -0.0;
        data[1] = f32::from_bits(1);
        data[2] = f32::MAX;
        data[3] = f32::MIN_POSITIVE;
        let img =
            StokesImage::from_data(2, 3, vec!["R".into(), "G".into(), "B".into()], data).unwrap();
        let json = round_trip(&img);
        let back: StokesImage = serde_json::from_str(&json).unwrap();
        let bits = |i: &StokesImage| i.data().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&img));
    }

    #[test]
    fn malformed_stokes_images_are_rejected() {
        let ok = r#"{"width":1,"height":1,"channels":["Y"],"data":[1.0,0.0,0.0,0.0]}"#;
        assert_eq!(
            serde_json::from_str::<StokesImage>(ok).unwrap(),
            StokesImage::from_data(1, 1, vec!["Y".into()], vec![1.0, 0.0, 0.0, 0.0]).unwrap()
        );
        let short = r#"{"width":1,"height":1,"channels":["Y"],"data":[1.0,0.0,0.0]}"#;
        assert!(image_error(short).contains("image data has 3 values, expected 4"));
        let long = r#"{"width":2,"height":1,"channels":["Y"],"data":[0,0,0,0,0,0,0,0,0]}"#;
        assert!(image_error(long).contains("has 9 values, expected 8"));
        let no_channels = r#"{"width":1,"height":1,"channels":[],"data":[]}"#;
        assert!(image_error(no_channels).contains("zero width, height or channels"));
        let zero = r#"{"width":0,"height":5,"channels":["Y"],"data":[]}"#;
        assert!(image_error(zero).contains("zero width"));
        let huge = format!(
            r#"{{"width":{},"height":2,"channels":["Y"],"data":[]}}"#,
            usize::MAX
        );
        assert!(image_error(&huge).contains("overflows"));
        // NaN and ±∞ are written as null by serde_json; null is not an f32.
        let nan =
            StokesImage::from_data(1, 1, vec!["Y".into()], vec![f32::NAN, 0.0, 0.0, 0.0]).unwrap();
        let json = serde_json::to_string(&nan).unwrap();
        assert!(json.contains("null"), "{json}");
        image_error(&json);
        // Unknown or missing fields, wrong types.
        image_error(r#"{"width":1,"height":1,"channels":["Y"],"data":[0,0,0,0],"extra":1}"#);
        image_error(r#"{"width":1,"height":1,"data":[0,0,0,0]}"#);
        image_error(r#"{"width":-1,"height":1,"channels":["Y"],"data":[0,0,0,0]}"#);
        image_error("[]");
        image_error("");
    }

    #[test]
    fn env_maps_validate_their_size() {
        let sky = Field::Rayleigh {
            sun: [0.0, 0.6, 0.8],
        };
        let map = sky
            .render(MapSpec::standard(Mapping::CubeMap), 12, 2, &["Y"])
            .unwrap();
        round_trip(&map);
        // The same pixels as an 8 × 3 image do not form a cube map (6n × n).
        let image = StokesImage::from_data(8, 3, vec!["Y".into()], map.image.data().to_vec());
        let image = image.unwrap();
        let json = serde_json::to_string(&serde_json::json!({
            "image": image,
            "spec": map.spec,
        }))
        .unwrap();
        let err = serde_json::from_str::<EnvMap>(&json)
            .unwrap_err()
            .to_string();
        assert!(err.contains("6n x n"), "{err}");
        // A perspective map with an invalid camera is rejected too.
        let spec: MapSpec = "perspective/fov=45".parse().unwrap();
        let mut value = serde_json::to_value(EnvMap::new(image, spec).unwrap()).unwrap();
        value["spec"]["mapping"]["Perspective"]["fov_deg"] = serde_json::json!(180.0);
        let err = serde_json::from_value::<EnvMap>(value)
            .unwrap_err()
            .to_string();
        assert!(err.contains("fov 180"), "{err}");
    }
}

#[cfg(feature = "bytemuck")]
mod bytemuck_features {
    use glam::Quat;
    use s2l2::envmap::StokesImage;
    use s2l2::{sh2, wigner, Complex};

    #[test]
    fn stokes_image_bytes_are_its_floats() {
        let data: Vec<f32> = (0..3 * 2 * 4).map(|i| i as f32 * 0.5 - 1.0).collect();
        let img = StokesImage::from_data(3, 2, vec!["Y".into()], data.clone()).unwrap();
        let bytes = img.as_bytes();
        assert_eq!(bytes.len(), data.len() * 4);
        let expect: Vec<u8> = data.iter().flat_map(|v| v.to_ne_bytes()).collect();
        assert_eq!(bytes, expect.as_slice());
        // A one-channel image is an RGBA32F texture: texel (x, y) at byte 16 (y w + x).
        let texel: &[f32; 4] = bytemuck::from_bytes(&bytes[16 * (3 + 2)..16 * (3 + 3)]);
        assert_eq!(*texel, img.get(2, 1, 0));
        assert_eq!(img.stokes_vectors()[3 + 2], img.get(2, 1, 0));
    }

    #[test]
    fn complex_results_are_the_raw_kernels_bytes() {
        // A quaternion whose largest component is in [1, 2): the typed API's exact power-of-two
        // rescaling leaves it as it is, so both paths run the same kernel on the same input.
        let q = [1.0_f32, 0.5, -0.25, 0.75];
        let typed = sh2::quaternion(Quat::from_xyzw(q[1], q[2], q[3], q[0]));
        let raw = s2l2::raw::f32::sh2_quaternion(q);
        assert_eq!(
            bytemuck::cast::<[Complex<f32>; 5], [[f32; 2]; 5]>(typed),
            raw
        );
        let d = wigner::quaternion(Quat::from_xyzw(q[1], q[2], q[3], q[0]));
        let d_raw = s2l2::raw::f32::wigner_d2_quaternion(q);
        assert_eq!(bytemuck::cast::<_, [[[f32; 2]; 5]; 5]>(d), d_raw);
    }

    #[test]
    fn glam_buffers_cast_to_floats() {
        // glam's quaternions are x, y, z, w in memory (the batch API reads them scalar first).
        let q = [Quat::from_xyzw(1.0, 2.0, 3.0, 4.0), Quat::IDENTITY];
        let f: &[f32] = bytemuck::cast_slice(&q);
        assert_eq!(f, &[1.0, 2.0, 3.0, 4.0, 0.0, 0.0, 0.0, 1.0]);
    }
}
