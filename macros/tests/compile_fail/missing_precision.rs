s2l2_macros::kernels!(sh2(quaternion));
fn main() {}
