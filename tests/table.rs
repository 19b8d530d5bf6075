//! The runtime kernel table (`s2l2::table::Entry`) is the generator's table
//! (`s2l2_codegen::table`), entry for entry, and each entry evaluates as the raw
//! kernel of its name.

mod common;

use s2l2::table::Entry;
use s2l2_codegen::table::entries;

#[test]
fn the_runtime_table_is_the_generators() {
    let generated = entries();
    assert_eq!(Entry::ALL.len(), generated.len());
    for (e, g) in Entry::ALL.iter().zip(&generated) {
        assert_eq!(e.name(), g.fn_name());
        assert_eq!(e.kernel(), g.kernel.name());
        assert_eq!(e.form(), g.form.name());
        assert_eq!(e.has_angles(), g.has_angles(), "{e}");
        assert_eq!(
            (e.frame_len(), e.second_len(), e.output_len()),
            (g.frame_len(), g.second_len(), g.output().len()),
            "{e}"
        );
        assert_eq!(e.summary(), g.summary());
        assert_eq!(e.name().parse::<Entry>(), Ok(*e));
    }
    assert!("sh2_nowhere".parse::<Entry>().is_err());
}

/// `Entry::eval` against a direct call of the raw kernel of the same name, for a
/// few entries of each shape (the generated match arms are the same code for all).
#[test]
fn eval_is_the_raw_kernel() {
    let mut rng = common::Rng(7);
    let mut x = [0.0f64; 9];
    x.iter_mut().for_each(|v| *v = rng.next());
    let (q, w, s) = (
        [x[0], x[1], x[2], x[3]],
        [0.6, 0.0, -0.8],
        [1.0, 0.2, -0.3, 0.1],
    );
    let mut out = vec![0.0; 50];

    Entry::Sh2ThetaPhi
        .eval(&x[..2], &[], &mut out[..10])
        .unwrap();
    let want = s2l2::raw::f64::sh2_theta_phi(x[0], x[1]);
    assert_eq!(out[..10], *want.as_flattened());

    Entry::WignerD2Matrix.eval(&x, &[], &mut out).unwrap();
    let cols = [[x[0], x[1], x[2]], [x[3], x[4], x[5]], [x[6], x[7], x[8]]];
    let want = s2l2::raw::f64::wigner_d2_matrix(cols);
    assert_eq!(out, want.as_flattened().as_flattened());

    Entry::EncodeQuaternion
        .eval(&q, &s, &mut out[..12])
        .unwrap();
    assert_eq!(out[..12], s2l2::raw::f64::encode_quaternion(q, s));

    let (r, rest) = out.split_at_mut(12);
    Entry::DecodeEuler.eval(&x[..3], r, &mut rest[..4]).unwrap();
    let r: [f64; 12] = r.try_into().unwrap();
    assert_eq!(rest[..4], s2l2::raw::f64::decode_euler(x[0], x[1], x[2], r));

    let up = [0.0, 0.0, 1.0];
    Entry::FramePerspective
        .eval(&w, &up, &mut out[..9])
        .unwrap();
    let want = s2l2::raw::f64::frame_perspective(w, up);
    assert_eq!(out[..9], *want.as_flattened());

    let mut o32 = [0.0f32; 4];
    let w32 = w.map(|v| v as f32);
    Entry::DecodeDuffLower
        .eval(&w32, &[0.5f32; 12], &mut o32)
        .unwrap();
    assert_eq!(o32, s2l2::raw::f32::decode_duff_lower(w32, [0.5; 12]));
}
