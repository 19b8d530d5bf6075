//! The CLI row parser (`cli/src/rows.rs`) on arbitrary text: never panics, and
//! every field it returns is non-empty, separator-free, at a column inside the
//! line, in order; `parse_row` agrees with `fields` on the count.
#![no_main]

use libfuzzer_sys::fuzz_target;
use s2l2_cli::rows;

const NAMES: [&str; 4] = ["a", "b", "c", "d"];

fuzz_target!(|data: &[u8]| {
    let Ok(line) = std::str::from_utf8(data) else {
        return;
    };
    let chars = line.chars().count();
    let _ = rows::is_ignored(line);
    let mut last = 0;
    let mut ok = 0;
    for f in rows::fields(line) {
        match f {
            Ok(f) => {
                assert!(!f.text.is_empty());
                assert!(!f.text.contains(',') && !f.text.contains(char::is_whitespace));
                assert!(f.column > last && f.column <= chars, "{f:?} in {line:?}");
                assert_eq!(f.number, ok + 1);
                assert_eq!(rows::column_of(line, f.number), Some(f.column));
                last = f.column;
                ok += 1;
            }
            Err(e) => {
                let c = e.column().expect("separator errors have a column");
                assert!(c >= 1 && c <= chars + 1, "{e:?} in {line:?}");
                let _ = e.to_string();
            }
        }
    }
    let mut out = [0.0f64; 4];
    match rows::parse_row(line, "fuzz", &NAMES, &mut out) {
        Ok(()) => assert_eq!(ok, 4),
        Err(e) => {
            let _ = (e.to_string(), e.column());
        }
    }
    let mut out32 = [0.0f32; 2];
    let _ = rows::parse_row(line, "fuzz", &NAMES[..2], &mut out32);
});
