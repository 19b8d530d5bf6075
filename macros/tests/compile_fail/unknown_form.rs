s2l2_macros::kernels!(precision = f64, wigner_d2(theta_phi));
fn main() {}
