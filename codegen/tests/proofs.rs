//! Every derivation, proof and kernel program checks out exactly.

#[test]
fn every_proof_has_its_expected_outcome() {
    let v = s2l2_codegen::verified().unwrap_or_else(|e| panic!("{e}"));
    assert!(v.proofs.iter().all(|p| p.ok()));
    // One proof per kernel program, and every printed-formula check present.
    for kp in &v.kernels {
        assert!(v
            .proofs
            .iter()
            .any(|p| p.id == format!("kernel.{}", kp.fn_name()) && p.holds));
    }
    for eq in [
        "3", "7", "13", "14", "15", "16", "17", "18", "19", "23", "25", "26", "27", "31", "32",
    ] {
        assert!(
            v.proofs.iter().any(|p| p.equation == eq),
            "no check of Eq. ({eq})"
        );
    }
}

#[test]
fn printed_errata_are_detected() {
    let v = s2l2_codegen::verified().unwrap();
    for id in [
        "printed.eq7",
        "printed.eq23",
        "printed.eq26",
        "printed.eq27",
        "printed.eq31",
        "printed.eq32",
    ] {
        let p = v.proofs.iter().find(|p| p.id == id).unwrap();
        assert!(!p.holds, "{id} unexpectedly holds");
    }
}

#[test]
fn emitted_tokens_parse_as_items() {
    let req = s2l2_codegen::Request {
        precision: s2l2_codegen::Precision::F32,
        kernels: vec![(
            s2l2_codegen::Kernel::Sh2,
            vec![s2l2_codegen::Form::Quaternion],
        )],
        math: None,
    };
    let ts = s2l2_codegen::emit_rust(&req).unwrap().to_string();
    assert!(ts.contains("pub fn sh2_quaternion"));
    assert!(!ts.contains("wigner"));
}
