//! Random short JavaScript programs over the bound API, for the property test
//! (`tests/js_props.rs`) and the fuzz target (`tests/fuzz/fuzz_targets/js_programs.rs`): bytes
//! decode into statements (method calls, property sets, Promise jobs, Path2D) with hostile
//! arguments, run under a small memory budget.

#![allow(dead_code)]

use dweet::js::{JsDweet, JsOptions};
use dweet::{Context, Dweet};
use std::time::Duration;

pub const VALUES: &[&str] = &[
    "0",
    "1",
    "-1",
    "0.5",
    "1e9",
    "-1e9",
    "1e308",
    "NaN",
    "Infinity",
    "undefined",
    "null",
    "''",
    "'red'",
    "'#0f08'",
    "'blur(3px) invert(1)'",
    "'bold 30px serif'",
    "'center'",
    "'evenodd'",
    "'copy'",
    "String.fromCharCode(0xd800)",
    "'x'.repeat(300)",
    "{}",
    "[]",
    "[1,2]",
    "c",
    "x",
    "new Path2D('M0 0L99 99')",
    "x.createImageData(3,3)",
    "Object.create(ImageData.prototype)",
    "t",
    "frame",
];

pub const METHODS: &[(&str, usize)] = &[
    ("fillRect", 4),
    ("clearRect", 4),
    ("strokeRect", 4),
    ("beginPath", 0),
    ("closePath", 0),
    ("moveTo", 2),
    ("lineTo", 2),
    ("rect", 4),
    ("arc", 5),
    ("ellipse", 7),
    ("quadraticCurveTo", 4),
    ("bezierCurveTo", 6),
    ("arcTo", 5),
    ("roundRect", 5),
    ("fill", 1),
    ("stroke", 1),
    ("clip", 1),
    ("isPointInPath", 3),
    ("save", 0),
    ("restore", 0),
    ("translate", 2),
    ("scale", 2),
    ("rotate", 1),
    ("transform", 6),
    ("setTransform", 6),
    ("resetTransform", 0),
    ("drawImage", 3),
    ("drawImage", 5),
    ("getImageData", 4),
    ("putImageData", 3),
    ("createImageData", 2),
    ("fillText", 3),
    ("strokeText", 4),
    ("measureText", 1),
    ("setLineDash", 1),
    ("getLineDash", 0),
    ("reset", 0),
];

pub const PROPS: &[&str] = &[
    "x.fillStyle",
    "x.strokeStyle",
    "x.globalAlpha",
    "x.globalCompositeOperation",
    "x.lineWidth",
    "x.lineCap",
    "x.lineJoin",
    "x.miterLimit",
    "x.font",
    "x.textAlign",
    "x.textBaseline",
    "x.shadowBlur",
    "x.shadowColor",
    "x.shadowOffsetX",
    "x.filter",
    "x.lineDashOffset",
    "x.imageSmoothingEnabled",
    "c.width",
    "c.height",
    "c.style",
    "c.style.filter",
    "c.style.background",
];

/// The program the bytes say: each statement takes a kind byte, a choice byte and up to
/// seven argument bytes.
pub fn decode(data: &[u8]) -> String {
    let mut it = data.iter().copied();
    let mut next = move || it.next();
    let mut stmts = Vec::new();
    while let Some(kind) = next() {
        let pick = next().unwrap_or(0) as usize;
        let mut arg = || VALUES[next().unwrap_or(0) as usize % VALUES.len()];
        let s = match kind % 11 {
            0..=3 => {
                let (m, n) = METHODS[pick % METHODS.len()];
                let args: Vec<&str> = (0..n).map(|_| arg()).collect();
                format!("x.{m}({})", args.join(","))
            }
            4..=6 => format!("{}={}", PROPS[pick % PROPS.len()], arg()),
            7 => format!("String({})", PROPS[pick % PROPS.len()]),
            8 => {
                let (m, n) = METHODS[pick % METHODS.len()];
                let args: Vec<&str> = (0..n).map(|_| arg()).collect();
                format!("Promise.resolve().then(()=>x.{m}({}))", args.join(","))
            }
            9 => format!("new Path2D({})", arg()),
            _ => "throw new Date()+performance.now()".to_string(),
        };
        stmts.push(s);
        if stmts.len() >= 12 {
            break;
        }
    }
    stmts.join(";")
}

/// Runs `code` for three frames; the messages of each frame and the canvas bytes.
pub fn run(code: &str) -> (Vec<String>, Option<Vec<u8>>) {
    let opts = JsOptions {
        memory: 160 << 20,
        frame_limit: Duration::from_secs(2),
        ..Default::default()
    };
    let mut d = JsDweet::new(code, opts).expect("the engine starts");
    let mut x = Context::new();
    let mut msgs = Vec::new();
    for n in 0..3u64 {
        x.set_frame(n + 1);
        d.frame(dweet::clock::t_of(n), &mut x);
        if let Some(e) = d.last_error() {
            msgs.push(e.message.clone());
        }
        if let Some(r) = d.last_refusal() {
            msgs.push(r.first.clone());
        }
    }
    (msgs, x.pixmap().map(|p| p.data().to_vec()))
}

pub const INTERNALS: &[&str] = &[
    "Error converting from js",
    "into type",
    "Underflow",
    "Overflow",
    "Conversion from string failed",
    "invalid utf-8",
    "InternalError: panic",
];

/// Runs `code` twice: panics on a binding-internal message or two runs that differ.
pub fn check(code: &str) {
    let (msgs, pixels) = run(code);
    for m in &msgs {
        for bad in INTERNALS {
            assert!(!m.contains(bad), "{code}\n  gave {m:?}");
        }
    }
    let (msgs2, pixels2) = run(code);
    assert_eq!(msgs, msgs2, "{code}");
    assert!(pixels == pixels2, "two runs of {code} differ");
}
