#[test]
fn all_proofs() {
    let t = std::time::Instant::now();
    let f = s2l2_codegen::derive::derive().unwrap();
    eprintln!("derive {:?}", t.elapsed());
    let ps = s2l2_codegen::proofs::prove_all(&f);
    eprintln!("prove {:?}", t.elapsed());
    for p in &ps { eprintln!("{} holds={} expected={} terms={}", p.id, p.holds, p.expected, p.terms); }
    assert!(ps.iter().all(|p| p.ok()));
}
