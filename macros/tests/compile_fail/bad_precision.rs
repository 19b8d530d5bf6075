s2l2_macros::kernels!(precision = f16, sh2(euler));
fn main() {}
