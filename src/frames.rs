//! The frame-list syntax of `--frames`: numbers and ranges such as `0,90,600`, `0..=120` or
//! `0..10`, parsed into a sorted list with errors that say what to type instead.

use anyhow::{bail, Result};

/// The largest frame number `capture` accepts (about 19 days of frames at 60 Hz).
pub const MAX_FRAME: u64 = 100_000_000;

/// Parses a frame list such as `0,90,600` or `0..=120` or `0..10` (ranges may be mixed with
/// numbers). Returns the frames sorted and deduplicated, with a message that says what to type
/// when the list is bad.
pub fn parse_frames(s: &str) -> Result<Vec<u64>> {
    let mut out = Vec::new();
    for part in s.split(',').map(str::trim) {
        if part.is_empty() {
            bail!("empty item in frame list {s:?}: use numbers separated by commas, like 0,90,600");
        }
        let num = |v: &str| -> Result<u64> {
            let n: u64 = v.trim().parse().map_err(|_| {
                anyhow::anyhow!("bad frame {v:?} in {s:?}: frames are whole numbers from 0, like 0,90,600 or 0..=120")
            })?;
            if n > MAX_FRAME {
                bail!("frame {n} is past the limit of {MAX_FRAME}");
            }
            Ok(n)
        };
        if let Some((a, b)) = part.split_once("..=") {
            let (a, b) = (num(a)?, num(b)?);
            if a > b {
                bail!("empty range {part:?}");
            }
            if b - a > 100_000 {
                bail!("range {part:?} asks for more than 100000 frames");
            }
            out.extend(a..=b);
        } else if let Some((a, b)) = part.split_once("..") {
            let (a, b) = (num(a)?, num(b)?);
            if a >= b {
                bail!("empty range {part:?}");
            }
            if b - a > 100_000 {
                bail!("range {part:?} asks for more than 100000 frames");
            }
            out.extend(a..b);
        } else {
            out.push(num(part)?);
        }
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_lists() {
        assert_eq!(parse_frames("0,90,600").unwrap(), vec![0, 90, 600]);
        assert_eq!(parse_frames("5, 1,5").unwrap(), vec![1, 5]);
        assert_eq!(parse_frames("0..3,10..=11").unwrap(), vec![0, 1, 2, 10, 11]);
        for bad in [
            "5,-1",
            "abc",
            "",
            "1,,2",
            "3..1",
            "0..=1000000",
            "999999999999",
        ] {
            let e = parse_frames(bad).unwrap_err().to_string();
            assert!(!e.is_empty(), "{bad}");
        }
        assert!(parse_frames("5,-1")
            .unwrap_err()
            .to_string()
            .contains("\"-1\""));
    }
}
