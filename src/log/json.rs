//! A small hand-written JSON writer for the per-step messages.
//!
//! The layouts of the per-step messages are fixed when the log is opened, so instead of
//! building `serde_json::Value`s the writer appends text to one reused buffer. Numbers are
//! checked as they are written: a non-finite value is an error (serde_json would silently
//! write `null`, which breaks every viewer's numeric field), reported with the field name.

use std::io::Write as _;

/// A non-finite number met while writing a field.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct NonFinite {
    /// The field that held it.
    pub field: String,
    /// The value (`NaN`, `inf`, `-inf`).
    pub value: f64,
}

/// Significant decimal digits of quaternion components: rounding each to 10 digits keeps the
/// norm within 1e-9 of 1.
pub(crate) const QUATERNION_DIGITS: u8 = 10;

/// Decimals of quaternion components (together with [`QUATERNION_DIGITS`]): components are
/// at most 1, so 10 decimals keep the norm within 1e-10 of 1 while the small `y` of a
/// rotation of a few degrees loses the digits beyond 1e-10.
pub(crate) const QUATERNION_DECIMALS: i32 = 10;

/// Exact powers of ten (10^0 ..= 10^22 are exactly representable as f64).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Round `v` to `digits` (1..=15) significant decimal digits. The result is the double
/// nearest to the rounded decimal, so its shortest round-trip text has at most that many
/// digits. Values too large or too small for the exact-power path are returned unchanged.
pub(crate) fn round_significant(v: f64, digits: u8) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let magnitude = v.abs().log10().floor() as i32;
    let e = i32::from(digits) - 1 - magnitude;
    if (0..=22).contains(&e) {
        let p = POW10[e as usize];
        let q = (v * p).round();
        if q.abs() < 9.0e15 {
            return q / p;
        }
    } else if (-22..0).contains(&e) {
        let p = POW10[(-e) as usize];
        return (v / p).round() * p;
    }
    v
}

/// A JSON object under construction in a byte buffer.
///
/// Call [`JsonBuf::clear`] and [`JsonBuf::begin`], then the field writers (which insert the
/// commas), then [`JsonBuf::end`]. Nested objects use [`JsonBuf::open`] /
/// [`JsonBuf::close`].
///
/// In the aligned layout ([`JsonBuf::aligned`]) every value keeps its trailing zeros (a
/// fixed count of decimals) and is right-aligned with leading spaces to the widest text this
/// buffer has written for the same value slot (the n-th value of the message), so messages of
/// a fixed layout keep their length and every field its byte position from one message to
/// the next. The buffer then also works as a template: after a complete message,
/// [`JsonBuf::clear`] keeps the text and the next message only overwrites the value slots in
/// place (keys, punctuation and strings are not written again). A value wider than its slot
/// sets [`JsonBuf::overflow`]; the caller then calls [`JsonBuf::reset`] and writes the
/// message again in full, which widens the slot. The template assumes the caller writes the
/// same fields in the same order each time (the per-step messages of a run do); a different
/// number of values also sets `overflow`.
#[derive(Debug)]
pub(crate) struct JsonBuf {
    /// The text written so far.
    pub buf: Vec<u8>,
    /// Whether the object being written needs a comma before its next field.
    needs_comma: bool,
    /// First non-finite value met since the last `clear` (writing continues so the caller
    /// can check once per message).
    pub error: Option<NonFinite>,
    /// Significant digits of signal values ([`JsonBuf::num_res`]).
    pub digits: u8,
    /// Whether [`JsonBuf::num_res`] applies its resolution (else it writes `digits`
    /// significant digits only).
    pub resolution: bool,
    /// Aligned layout (see the type's doc).
    pub aligned: bool,
    /// A value did not fit its slot while refilling the template: write the message again
    /// after [`JsonBuf::reset`].
    pub overflow: bool,
    /// Start and width of each value slot (aligned layout).
    slots: Vec<(u32, u16)>,
    /// Index of the next value slot in the message being written.
    slot: usize,
    /// Most fraction digits of a time written so far (aligned layout).
    time_decimals: usize,
    /// `buf` holds a complete aligned message whose slots can be refilled.
    template: bool,
    /// Refilling the template (structure writers do nothing).
    filling: bool,
}

impl Default for JsonBuf {
    fn default() -> Self {
        Self::new(7)
    }
}

impl JsonBuf {
    /// An empty buffer writing signal values with `digits` significant digits.
    pub fn new(digits: u8) -> Self {
        Self {
            buf: Vec::new(),
            needs_comma: false,
            error: None,
            digits,
            resolution: true,
            aligned: false,
            overflow: false,
            slots: Vec::new(),
            slot: 0,
            time_decimals: 0,
            template: false,
            filling: false,
        }
    }

    /// Start the next message: forget any error; empty the buffer, or (aligned layout, after
    /// a complete message) keep it as the template to refill.
    pub fn clear(&mut self) {
        self.error = None;
        self.overflow = false;
        self.slot = 0;
        self.filling = self.aligned && self.template;
        if !self.filling {
            self.buf.clear();
            self.needs_comma = false;
            self.template = false;
        }
    }

    /// Drop the template (the next message is written in full), then [`JsonBuf::clear`].
    pub fn reset(&mut self) {
        self.template = false;
        self.clear();
    }

    /// After a value's text was appended at `start`: in full writing, right-align it to its
    /// slot's width (aligned layout); while refilling, move it into its slot.
    fn place(&mut self, start: usize) {
        if !self.aligned {
            return;
        }
        let len = self.buf.len() - start;
        let k = self.slot;
        self.slot += 1;
        if self.filling {
            match self.slots.get(k) {
                Some(&(at, width)) if len <= usize::from(width) => {
                    let (at, width) = (at as usize, usize::from(width));
                    let pad = width - len;
                    self.buf.copy_within(start..start + len, at + pad);
                    self.buf[at..at + pad].fill(b' ');
                }
                _ => self.overflow = true,
            }
            self.buf.truncate(start);
            return;
        }
        if k == self.slots.len() {
            self.slots.push((0, 0));
        }
        let width = usize::from(self.slots[k].1);
        if len < width {
            let pad = width - len;
            self.buf.resize(start + width, b' ');
            self.buf.copy_within(start..start + len, start + pad);
            self.buf[start..start + pad].fill(b' ');
        }
        self.slots[k] = (
            start as u32,
            len.max(width).min(usize::from(u16::MAX)) as u16,
        );
    }

    /// Start the root object.
    pub fn begin(&mut self) {
        if self.filling {
            return;
        }
        self.buf.push(b'{');
        self.needs_comma = false;
    }

    /// End the root object.
    pub fn end(&mut self) {
        if self.filling {
            if self.slot != self.slots.len() {
                self.overflow = true;
            }
            return;
        }
        self.buf.push(b'}');
        self.needs_comma = true;
        self.template = self.aligned;
    }

    fn key(&mut self, name: &str) {
        if self.filling {
            return;
        }
        if self.needs_comma {
            self.buf.push(b',');
        }
        self.buf.push(b'"');
        // Field names are built from validated identifiers (see `RunInfo::validate`), so
        // they need no escaping.
        self.buf.extend_from_slice(name.as_bytes());
        self.buf.extend_from_slice(b"\":");
        self.needs_comma = true;
    }

    /// Start a nested object field `name`.
    pub fn open(&mut self, name: &str) {
        if self.filling {
            return;
        }
        self.key(name);
        self.buf.push(b'{');
        self.needs_comma = false;
    }

    /// Close the nested object.
    pub fn close(&mut self) {
        if self.filling {
            return;
        }
        self.buf.push(b'}');
        self.needs_comma = true;
    }

    /// Start an array field `name` (of objects: [`JsonBuf::element`] each, then
    /// [`JsonBuf::close`] it; finally [`JsonBuf::close_array`]).
    pub fn open_array(&mut self, name: &str) {
        if self.filling {
            return;
        }
        self.key(name);
        self.buf.push(b'[');
        self.needs_comma = false;
    }

    /// Start the next object element of the current array.
    pub fn element(&mut self) {
        if self.filling {
            return;
        }
        if self.needs_comma {
            self.buf.push(b',');
        }
        self.buf.push(b'{');
        self.needs_comma = false;
    }

    /// Close the current array.
    pub fn close_array(&mut self) {
        if self.filling {
            return;
        }
        self.buf.push(b']');
        self.needs_comma = true;
    }

    fn check(&mut self, name: &str, v: f64) -> bool {
        if v.is_finite() {
            true
        } else {
            if self.error.is_none() {
                self.error = Some(NonFinite {
                    field: name.to_string(),
                    value: v,
                });
            }
            // Keep the text valid JSON; the message is discarded by the caller anyway.
            self.buf.push(b'0');
            false
        }
    }

    /// A signal value rounded to `self.digits` significant digits but no finer than
    /// 10^-`decimals` (the resolution of its unit), if `self.resolution` is on.
    pub fn num_res(&mut self, name: &str, v: f64, decimals: i32) {
        let decimals = if self.resolution { decimals } else { i32::MAX };
        self.num_digits_res(name, v, self.digits, decimals);
    }

    /// A value rounded to `digits` significant digits and to at most `decimals` decimals.
    pub fn num_digits_res(&mut self, name: &str, v: f64, digits: u8, decimals: i32) {
        self.key(name);
        let start = self.buf.len();
        if self.check(name, v) {
            write_rounded(&mut self.buf, v, digits, decimals, self.aligned);
        }
        self.place(start);
    }

    /// A time in seconds from nanoseconds, as the exact decimal (`12`, `0.57`,
    /// `3.000000001`): the shortest text that reads back as `t_ns / 1e9` (in the aligned
    /// layout with trailing zeros up to the most fraction digits written so far).
    pub fn time_s(&mut self, name: &str, t_ns: u64) {
        self.key(name);
        let start = self.buf.len();
        write_u64(&mut self.buf, t_ns / 1_000_000_000);
        let mut frac = t_ns % 1_000_000_000;
        let mut width = 0;
        if frac != 0 {
            width = 9;
            while frac.is_multiple_of(10) {
                frac /= 10;
                width -= 1;
            }
        }
        let mut digits = width;
        if self.aligned {
            self.time_decimals = self.time_decimals.max(width);
            digits = self.time_decimals;
        }
        if digits > 0 {
            self.buf.push(b'.');
            let mut d = [b'0'; 9];
            for i in (0..width).rev() {
                d[i] = b'0' + (frac % 10) as u8;
                frac /= 10;
            }
            self.buf.extend_from_slice(&d[..digits]);
        }
        self.place(start);
    }

    /// An unsigned integer.
    pub fn uint(&mut self, name: &str, v: u64) {
        self.key(name);
        let start = self.buf.len();
        write_u64(&mut self.buf, v);
        self.place(start);
    }

    /// A boolean.
    pub fn boolean(&mut self, name: &str, v: bool) {
        self.key(name);
        let start = self.buf.len();
        self.buf
            .extend_from_slice(if v { b"true" } else { b"false" });
        self.place(start);
    }

    /// A string (escaped). Not a value slot: while refilling a template it is not written
    /// again, so it must be the same in every message of the buffer.
    pub fn string(&mut self, name: &str, v: &str) {
        if self.filling {
            return;
        }
        self.key(name);
        write_json_string(&mut self.buf, v);
    }

    /// A `{sec, nsec}` time stamp from nanoseconds.
    pub fn stamp(&mut self, name: &str, t_ns: u64) {
        self.open(name);
        self.uint("sec", t_ns / 1_000_000_000);
        self.uint("nsec", t_ns % 1_000_000_000);
        self.close();
    }

    /// Raw JSON text as the value of field `name` (the caller guarantees it is valid). Not a
    /// value slot (like [`JsonBuf::string`]).
    pub fn raw(&mut self, name: &str, json: &str) {
        if self.filling {
            return;
        }
        self.key(name);
        self.buf.extend_from_slice(json.as_bytes());
    }
}

/// Decimal exponent floor(log10 a) of a finite a > 0. From the binary exponent e2,
/// floor(e2·log10 2) (as the integer product e2·78913 >> 18, exact for |e2| < 1700) is the
/// answer or one less; one comparison decides. Falls back to `log10` outside 1e-22..1e22.
fn decimal_exponent(a: f64) -> i32 {
    if !(1e-22..1e22).contains(&a) {
        return a.log10().floor() as i32;
    }
    let e2 = ((a.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    let k = (e2 * 78_913) >> 18;
    let next = k + 1;
    let above = if next >= 0 {
        a >= POW10[next as usize]
    } else {
        a * POW10[(-next) as usize] >= 1.0
    };
    if above {
        next
    } else {
        k
    }
}

/// Write finite `v` rounded to `digits` significant digits, as the shortest decimal text of
/// that rounded value (`0.1234568`, `-12.5`, `123457000`, exponent form for magnitudes below
/// 1e-6 or of 1e15 and above). Equivalent to formatting [`round_significant`] with `{:?}`,
/// without the float-to-text search.
#[cfg(test)]
fn write_significant(out: &mut Vec<u8>, v: f64, digits: u8) {
    write_rounded(out, v, digits, i32::MAX, false);
}

/// Write finite `v` rounded to `digits` significant digits, or to `max_decimals` decimals
/// where that is coarser: the text of `round(v·10^k)/10^k` with
/// `k = min(digits − 1 − floor(log10 |v|), max_decimals)` (`0` when that rounds to zero).
/// `max_decimals` = `i32::MAX` is [`write_significant`].
fn write_rounded(out: &mut Vec<u8>, v: f64, digits: u8, max_decimals: i32, keep_zeros: bool) {
    let zero = |out: &mut Vec<u8>| {
        out.push(b'0');
        if keep_zeros && (1..=22).contains(&max_decimals) {
            out.push(b'.');
            out.resize(out.len() + max_decimals as usize, b'0');
        }
    };
    if v == 0.0 {
        zero(out);
        return;
    }
    let a = v.abs();
    let half_step = match max_decimals {
        k @ 0..=22 => 0.5 / POW10[k as usize],
        k @ -22..=-1 => 0.5 * POW10[(-k) as usize],
        _ => 0.0,
    };
    if a < half_step {
        zero(out);
        return;
    }
    let mag = decimal_exponent(a);
    let d = i32::from(digits);
    let e = (d - 1 - mag).min(max_decimals);
    if !(-8..=22).contains(&e) || !(1e-6..1e15).contains(&a) {
        let r = if e == d - 1 - mag {
            round_significant(v, digits)
        } else if (0..=22).contains(&e) {
            // coarser than `digits` significant digits: round to the decimals directly
            (v * POW10[e as usize]).round() / POW10[e as usize]
        } else if (-22..0).contains(&e) {
            (v / POW10[(-e) as usize]).round() * POW10[(-e) as usize]
        } else {
            round_significant(v, digits)
        };
        write_f64(out, r);
        return;
    }
    // a·10^e < 10^digits ≤ 10^15 < 2^53, so adding ½ and truncating rounds (ties up) exactly
    // and inline, without a libm call.
    let mut q = (if e >= 0 {
        a * POW10[e as usize]
    } else {
        a / POW10[(-e) as usize]
    } + 0.5) as u64;
    let mut e = e;
    // rounding up can add a digit (9.9999996 -> 10.00000)
    if q >= POW10[d as usize] as u64 {
        q /= 10;
        e -= 1;
    }
    if q == 0 {
        zero(out);
        return;
    }
    // The value is q · 10^-e: its text is built right to left in a stack buffer.
    let mut t = [0u8; 48];
    let mut i = t.len();
    let mut x = q;
    if e <= 0 {
        for _ in 0..-e {
            i -= 1;
            t[i] = b'0';
        }
    } else {
        let mut f = e as usize;
        if !keep_zeros {
            while f > 0 && x.is_multiple_of(10) {
                x /= 10;
                f -= 1;
            }
        }
        for _ in 0..f {
            i -= 1;
            t[i] = b'0' + (x % 10) as u8;
            x /= 10;
        }
        if f > 0 {
            i -= 1;
            t[i] = b'.';
        }
    }
    loop {
        i -= 1;
        t[i] = b'0' + (x % 10) as u8;
        x /= 10;
        if x == 0 {
            break;
        }
    }
    if v < 0.0 {
        i -= 1;
        t[i] = b'-';
    }
    out.extend_from_slice(&t[i..]);
}

/// Write `v` in decimal.
fn write_u64(out: &mut Vec<u8>, mut v: u64) {
    let mut d = [0u8; 20];
    let mut i = 20;
    loop {
        i -= 1;
        d[i] = b'0' + (v % 10) as u8;
        v /= 10;
        if v == 0 {
            break;
        }
    }
    out.extend_from_slice(&d[i..]);
}

/// Write a finite f64 in its shortest round-trip form. Rust's `Debug` form is valid JSON:
/// `1.0`, `-0.25`, `1e-7`, `1e16` (exponent form for very small and very large magnitudes).
fn write_f64(out: &mut Vec<u8>, v: f64) {
    debug_assert!(v.is_finite());
    let _ = write!(out, "{v:?}");
}

/// Append `s` as a JSON string literal.
pub(crate) fn write_json_string(out: &mut Vec<u8>, s: &str) {
    out.push(b'"');
    for &b in s.as_bytes() {
        // multi-byte UTF-8 sequences have every byte ≥ 0x80 and pass through unchanged
        match b {
            b'"' => out.extend_from_slice(b"\\\""),
            b'\\' => out.extend_from_slice(b"\\\\"),
            b'\n' => out.extend_from_slice(b"\\n"),
            b'\r' => out.extend_from_slice(b"\\r"),
            b'\t' => out.extend_from_slice(b"\\t"),
            b if b < 0x20 => {
                let _ = write!(out, "\\u{b:04x}");
            }
            b => out.push(b),
        }
    }
    out.push(b'"');
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn object_is_valid_json_and_round_trips() {
        let mut j = JsonBuf::default();
        j.begin();
        j.time_s("t_s", 10_000_000);
        j.time_s("t2_s", 3_000_000_001);
        j.time_s("t3_s", 12_000_000_000);
        j.time_s("t4_s", 0);
        j.uint("n", 1_234_567_890_123);
        j.num_res("heave_m", -0.123_456_789_1, i32::MAX);
        j.boolean("flag", true);
        j.string("name", "a \"quoted\"\nline");
        j.stamp("timestamp", 1_500_000_001);
        j.end();
        assert!(j.error.is_none());
        let v: serde_json::Value = serde_json::from_slice(&j.buf).unwrap();
        assert_relative_eq!(v["t_s"].as_f64().unwrap(), 0.01);
        let text = String::from_utf8_lossy(&j.buf).to_string();
        for part in [
            "\"t_s\":0.01,",
            "\"t2_s\":3.000000001,",
            "\"t3_s\":12,",
            "\"t4_s\":0,",
            "\"n\":1234567890123,",
        ] {
            assert!(text.contains(part), "{part} in {text}");
        }
        assert_relative_eq!(v["heave_m"].as_f64().unwrap(), -0.123_456_8);
        assert_eq!(v["flag"], true);
        assert_eq!(v["name"], "a \"quoted\"\nline");
        assert_eq!(v["timestamp"]["sec"], 1);
        assert_eq!(v["timestamp"]["nsec"], 500_000_001);
    }

    #[test]
    fn non_finite_is_an_error_not_null() {
        let mut j = JsonBuf::default();
        j.begin();
        j.num_res("a_m", 1.0, 5);
        j.num_res("b_m", f64::NAN, 5);
        j.num_digits_res("c_m", f64::INFINITY, 6, 5);
        j.end();
        let e = j.error.clone().unwrap();
        assert_eq!(e.field, "b_m");
        assert!(!String::from_utf8_lossy(&j.buf).contains("null"));
        // Still parseable, although the caller discards it.
        let _: serde_json::Value = serde_json::from_slice(&j.buf).unwrap();
    }

    #[test]
    fn decimal_exponent_is_floor_log10() {
        for e in -21..21 {
            // (exact powers of ten below 1 are not doubles, so mantissa 1 is left out there)
            for m in [1.000_000_1, 2.5, 9.999_999, 5.0] {
                let v = m * 10f64.powi(e);
                let want = v.log10().floor() as i32;
                assert_eq!(decimal_exponent(v), want, "{v:e}");
            }
        }
        for e in 0..22 {
            assert_eq!(decimal_exponent(10f64.powi(e)), e);
        }
        assert_eq!(decimal_exponent(0.1), -1);
        assert_eq!(decimal_exponent(1e-300), -300);
    }

    #[test]
    fn fast_formatting_matches_rounded_shortest_text() {
        let mut rng = crate::rng::Rng::new(11);
        let check = |v: f64, digits: u8| {
            let mut s = Vec::new();
            write_significant(&mut s, v, digits);
            let s = String::from_utf8(s).unwrap();
            let parsed: f64 = s.parse().unwrap();
            let want = round_significant(v, digits);
            assert!(
                parsed.to_bits() == want.to_bits() || (parsed - want).abs() <= want.abs() * 1e-15,
                "{v} ({digits} digits): wrote {s}, want {want:?}"
            );
            assert!(!s.ends_with('.') && !s.contains("e+"), "{s}");
        };
        for &v in &[
            1.0,
            -1.0,
            0.5,
            10.0,
            9.999_999_6,
            0.099_999_99,
            123_456_789.0,
            1.0e-5,
            -2.5e-6,
            15.0,
            1e14,
            0.001,
            100.0,
            99.5,
            1.0e-7,
            3.0e17,
        ] {
            for d in [3, 6, 7, 10] {
                check(v, d);
            }
        }
        for _ in 0..20_000 {
            let m = rng.uniform() * 2.0 - 1.0;
            let e = (rng.uniform() * 24.0 - 10.0).floor() as i32;
            check(m * 10f64.powi(e), 6);
            check(m * 10f64.powi(e), 10);
        }
        let text = |v: f64| {
            let mut s = Vec::new();
            write_significant(&mut s, v, 6);
            String::from_utf8(s).unwrap()
        };
        assert_eq!(text(0.123_456_789), "0.123457");
        assert_eq!(text(-15.0), "-15");
        assert_eq!(text(0.000_012_5), "0.0000125");
    }

    /// `write_rounded`: `digits` significant digits, or `decimals` decimals where coarser,
    /// against `round(v·10^k)/10^k` computed directly.
    #[test]
    fn unit_resolution_rounds_to_the_coarser_of_digits_and_decimals() {
        let text = |v: f64, decimals: i32| {
            let mut s = Vec::new();
            write_rounded(&mut s, v, 6, decimals, false);
            String::from_utf8(s).unwrap()
        };
        assert_eq!(text(0.241_117_3, 5), "0.24112"); // decimals win
        assert_eq!(text(14.403_64, 4), "14.4036"); // both give 4 decimals
        assert_eq!(text(628_082.4, 1), "628082"); // significant digits win
        assert_eq!(text(-21_720_149.0, 0), "-21720100");
        assert_eq!(text(0.000_004, 5), "0"); // below half a step: zero, no sign
        assert_eq!(text(-0.000_006, 5), "-0.00001");
        assert_eq!(text(9.999_996, 5), "10");
        assert_eq!(text(7e-7, 6), "1e-6"); // exponent form below 1e-6, as before
        assert_eq!(text(-4.4e-7, 6), "0");
        assert_eq!(text(0.058_274_321_15, i32::MAX), "0.0582743");
        let mut rng = crate::rng::Rng::new(5);
        for _ in 0..20_000 {
            let m = rng.uniform() * 2.0 - 1.0;
            let v = m * 10f64.powi((rng.uniform() * 14.0 - 8.0).floor() as i32);
            let decimals = (rng.uniform() * 9.0).floor() as i32 - 1;
            let s = text(v, decimals);
            let parsed: f64 = s.parse().unwrap();
            let k = if v == 0.0 {
                decimals
            } else {
                (5 - v.abs().log10().floor() as i32).min(decimals)
            };
            let want = (v * 10f64.powi(k)).round() / 10f64.powi(k);
            assert!(
                (parsed - want).abs() <= want.abs() * 1e-14 + 1e-300,
                "{v} ({decimals} decimals): wrote {s}, want {want:?}"
            );
            assert!(!s.ends_with('.') && !s.contains("e+") && s != "-0", "{s}");
        }
    }

    /// Aligned layout: trailing zeros kept, values right-aligned to their slot's width, the
    /// message length constant while no value outgrows its slot.
    #[test]
    fn aligned_layout_keeps_positions() {
        let mut j = JsonBuf::new(6);
        j.aligned = true;
        let mut texts = Vec::new();
        for (t_ns, v, b) in [
            (0, -15.0, true),
            (10_000_000, 2.5, false),
            (20_000_000, 0.0, true),
        ] {
            let write = |j: &mut JsonBuf| {
                j.begin();
                j.time_s("t_s", t_ns);
                j.num_res("a_deg", v, 4);
                j.boolean("flag", b);
                j.string("name", "hull");
                j.end();
            };
            j.clear();
            write(&mut j);
            // the first two messages widen slots (t_s, flag): written again in full
            assert_eq!(j.overflow, t_ns == 10_000_000, "{t_ns}");
            if j.overflow {
                j.reset();
                write(&mut j);
            }
            texts.push(String::from_utf8(j.buf.clone()).unwrap());
        }
        assert_eq!(
            texts[0],
            r#"{"t_s":0,"a_deg":-15.0000,"flag":true,"name":"hull"}"#
        );
        assert_eq!(
            texts[1],
            r#"{"t_s":0.01,"a_deg":  2.5000,"flag":false,"name":"hull"}"#
        );
        assert_eq!(
            texts[2],
            r#"{"t_s":0.02,"a_deg":  0.0000,"flag": true,"name":"hull"}"#
        );
        assert_eq!(texts[1].len(), texts[2].len());
    }

    /// Refilling the template gives the same bytes as writing each message in full (with the
    /// same slot widths), including the steps where a value outgrows its slot.
    #[test]
    fn refill_equals_full_write() {
        let write = |j: &mut JsonBuf, k: u64, x: f64, y: f64| {
            j.begin();
            j.time_s("t_s", k * 10_000_000);
            j.open("o");
            j.num_res("x_m", x, 5);
            j.close();
            j.open_array("list");
            for i in 0..3 {
                j.element();
                j.num_res("y_n", y * i as f64, 1);
                j.boolean("b", y > 0.0);
                j.close();
            }
            j.close_array();
            j.uint("n", k * k);
            j.end();
        };
        let (mut refill, mut full) = (JsonBuf::new(6), JsonBuf::new(6));
        refill.aligned = true;
        full.aligned = true;
        let mut rng = crate::rng::Rng::new(3);
        let mut overflows = 0;
        for k in 0..2000 {
            let scale = 10f64.powi((rng.uniform() * 8.0) as i32 - 3);
            let (x, y) = ((rng.uniform() - 0.5) * scale, (rng.uniform() - 0.5) * 1e4);
            refill.clear();
            write(&mut refill, k, x, y);
            if refill.overflow {
                overflows += 1;
                refill.reset();
                write(&mut refill, k, x, y);
                assert!(!refill.overflow);
            }
            full.reset();
            write(&mut full, k, x, y);
            assert_eq!(
                String::from_utf8_lossy(&refill.buf),
                String::from_utf8_lossy(&full.buf),
                "step {k}"
            );
            let v: serde_json::Value = serde_json::from_slice(&refill.buf).unwrap();
            assert_eq!(v["n"], k * k);
        }
        assert!(overflows > 3, "{overflows} overflows");
    }

    #[test]
    fn rounding_keeps_seven_significant_digits() {
        for &(v, r) in &[
            (123_456_789.0, 123_456_800.0),
            (0.000_123_456_789, 0.000_123_456_8),
            (-9.999_999_99, -10.0),
            (1.0e-30, 1.0e-30),
            (0.0, 0.0),
        ] {
            assert_relative_eq!(round_significant(v, 7), r, max_relative = 1e-15);
        }
        // Shortest text of a rounded value has at most 7 significant digits.
        let s = format!("{:?}", round_significant(0.123_456_789_123, 7));
        assert_eq!(s, "0.1234568");
        let s = format!("{:?}", round_significant(98_765.432_1, 7));
        assert_eq!(s, "98765.43");
    }
}
