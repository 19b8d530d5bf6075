s2l2_macros::kernels!(precision = f32, sh3(quaternion));
fn main() {}
