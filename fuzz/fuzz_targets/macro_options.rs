//! The `kernels!` option parser (`macros/src/options.rs`, compiled in here since
//! a proc-macro crate exports only macros) on arbitrary token streams: never
//! panics; every accepted request names at least one kernel with at least one
//! form, each form belongs to its kernel, nothing twice, and with `examples = path`
//! every kernel an example calls is requested.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[allow(dead_code)]
#[path = "../../macros/src/options.rs"]
mod options;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(tokens) = text.parse::<proc_macro2::TokenStream>() else {
        return;
    };
    match options::parse(tokens) {
        Ok(parsed) => {
            let req = &parsed.request;
            assert!(!req.kernels.is_empty());
            for (i, (k, forms)) in req.kernels.iter().enumerate() {
                assert!(!forms.is_empty());
                assert!(forms.iter().all(|f| k.forms().contains(f)));
                assert!(req.kernels[..i].iter().all(|(k2, _)| k2 != k));
                for (j, f) in forms.iter().enumerate() {
                    assert!(!forms[..j].contains(f));
                    // With doc examples, each example's dependencies were requested too.
                    if parsed.style.examples.is_some() {
                        if let Some((k2, f2)) = s2l2_codegen::examples::needs(*k, *f) {
                            assert!(req.kernels.iter().any(|(k, fs)| *k == k2 && fs.contains(&f2)));
                        }
                    }
                }
            }
        }
        Err(e) => {
            let _ = e.to_compile_error();
        }
    }
});
