s2l2_macros::kernels!(precision = f32, sh2());
fn main() {}
