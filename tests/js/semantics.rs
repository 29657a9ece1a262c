//! The JavaScript conversions `R` relies on, checked against Node (V8) itself: number printing,
//! ToInt32 (`|0`), and the site's `R` string. Skipped with a message when `node` is missing.

use dweet::{js_number_to_string, to_int32};
use std::process::Command;

fn node_available() -> bool {
    Command::new("node")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Deterministic values covering the special cases and the number-printing thresholds.
fn values() -> Vec<f64> {
    let mut v = vec![
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        1e-7,
        1.5e-7,
        1e-6,
        1e21,
        1e20,
        123456789012345680000.0,
        1e300,
        -1e300,
        5e-324,
        f64::MAX,
        f64::MIN_POSITIVE,
        2147483648.0,
        2147483653.0,
        4294967296.0,
        4294967303.0,
        -2147483649.0,
        300.7,
        -300.7,
        0.1 + 0.2,
        1.0 / 3.0,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        255.99999,
        1e-7 * 3.0,
    ];
    let mut s = 0x9e3779b97f4a7c15u64;
    for _ in 0..2000 {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        let bits = s;
        let f = f64::from_bits(bits);
        if f.is_finite() {
            v.push(f);
        }
        v.push((s % 100_000) as f64 / 7.0 - 5000.0);
        v.push(((s >> 11) as f64 / (1u64 << 53) as f64) * 1e-5);
    }
    v
}

#[test]
fn number_printing_and_int32_match_v8() {
    if !node_available() {
        eprintln!("skipped: node not found (install Node.js to check JS semantics against V8)");
        return;
    }
    let vals = values();
    let bits: Vec<String> = vals
        .iter()
        .map(|v| format!("{:016x}", v.to_bits()))
        .collect();
    let script = r#"
        const lines = require('fs').readFileSync(0, 'utf8').trim().split('\n');
        const R=(r,g,b,a)=>"rgba("+(r|0)+","+(g|0)+","+(b|0)+","+(a===undefined?1:a)+")";
        const out = lines.map(h => {
            const buf = Buffer.from(h, 'hex'); const v = buf.readDoubleBE(0);
            return [String(v), (v|0), R(v, v*3, -v, v)].join('\t');
        });
        process.stdout.write(out.join('\n'));
    "#;
    let mut child = Command::new("node")
        .args(["-e", script])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(bits.join("\n").as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), vals.len());
    for (v, line) in vals.iter().zip(lines) {
        let cols: Vec<&str> = line.split('\t').collect();
        assert_eq!(js_number_to_string(*v), cols[0], "printing {v:e}");
        assert_eq!(to_int32(*v).to_string(), cols[1], "ToInt32 {v:e}");
        assert_eq!(
            dweet::R(*v, *v * 3.0, -*v, *v).to_string(),
            cols[2],
            "R of {v:e}"
        );
    }
}

/// Frames where the clock is checked against V8: the start, the issue's extremes, and the
/// edges of ToInt32's range.
const CLOCK_FRAMES: &[u64] = &[
    0,
    1,
    59,
    60,
    1_000_000,
    1_000_000_000,
    2_147_483_647,
    2_147_483_648,
    4_294_967_296,
    (1u64 << 53) / 60,
];

#[test]
fn the_clock_is_v8s_at_extreme_frames() {
    if !node_available() {
        eprintln!("skipped: node not found (install Node.js to check JS semantics against V8)");
        return;
    }
    let list: Vec<String> = CLOCK_FRAMES.iter().map(|n| n.to_string()).collect();
    let script = format!(
        "for (const n of [{}]) {{ const t = n/60 + (n>0 ? 0.000001 : 0); \
         const b = Buffer.alloc(8); b.writeDoubleBE(t); \
         console.log(b.toString('hex'), t*60|0, Math.floor(t*60)); }}",
        list.join(",")
    );
    let out = Command::new("node").args(["-e", &script]).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    for (&n, line) in CLOCK_FRAMES.iter().zip(text.lines()) {
        let cols: Vec<&str> = line.split(' ').collect();
        let t = dweet::clock::t_of(n);
        assert_eq!(format!("{:016x}", t.to_bits()), cols[0], "t at frame {n}");
        assert_eq!(
            dweet::clock::frame_from_t(t).to_string(),
            cols[1],
            "t*60|0 at frame {n}"
        );
        assert_eq!(
            ((t * 60.0).floor() as u64).to_string(),
            cols[2],
            "floor(t*60) at frame {n}"
        );
    }
}
