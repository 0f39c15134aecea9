//! A byte-level BVH tokenizer: whitespace-separated tokens with 1-based line and column, and a
//! fast exact decimal parser. No allocation per token.

/// One whitespace-delimited token.
#[derive(Debug, Clone, Copy)]
pub(super) struct Token<'a> {
    pub text: &'a [u8],
    pub line: usize,
    pub col: usize,
}

impl Token<'_> {
    /// Whether the token spells `word`, ignoring ASCII case.
    pub fn is(&self, word: &str) -> bool {
        self.text.eq_ignore_ascii_case(word.as_bytes())
    }
}

/// Whitespace in BVH: spaces, tabs, CR, LF, form feed and vertical tab.
#[inline]
pub(super) fn is_space(byte: u8) -> bool {
    matches!(byte, b' ' | b'\t' | b'\r' | b'\n' | 0x0b | 0x0c)
}

/// Whitespace that does not end a line.
#[inline]
fn is_inline_space(byte: u8) -> bool {
    matches!(byte, b' ' | b'\t' | b'\r' | 0x0b | 0x0c)
}

/// A cursor over the bytes of a BVH file (cheap to copy, for one-token look-ahead).
#[derive(Clone, Copy)]
pub(super) struct Lexer<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
    line_start: usize,
}

impl<'a> Lexer<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Self {
            bytes,
            pos: 0,
            line: 1,
            line_start: 0,
        }
    }

    /// The current 1-based line and column.
    pub fn position(&self) -> (usize, usize) {
        (self.line, self.pos - self.line_start + 1)
    }

    /// Bytes not yet consumed.
    pub fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }

    /// Skips all whitespace, newlines included, and comments: a `#` where a token would
    /// start comments out the rest of its line (a take's BVH names its start timecode so).
    #[inline]
    pub fn skip_space(&mut self) {
        while let Some(&byte) = self.bytes.get(self.pos) {
            if byte == b'\n' {
                self.pos += 1;
                self.line += 1;
                self.line_start = self.pos;
            } else if is_space(byte) {
                self.pos += 1;
            } else if byte == b'#' {
                while self.bytes.get(self.pos).is_some_and(|&b| b != b'\n') {
                    self.pos += 1;
                }
            } else {
                break;
            }
        }
    }

    /// Skips whitespace up to (not past) the end of the line.
    #[inline]
    fn skip_inline_space(&mut self) {
        while self
            .bytes
            .get(self.pos)
            .is_some_and(|&byte| is_inline_space(byte))
        {
            self.pos += 1;
        }
    }

    #[inline]
    fn take_token(&mut self) -> Option<Token<'a>> {
        let start = self.pos;
        while self
            .bytes
            .get(self.pos)
            .is_some_and(|&byte| !is_space(byte))
        {
            self.pos += 1;
        }
        (self.pos > start).then(|| Token {
            text: &self.bytes[start..self.pos],
            line: self.line,
            col: start - self.line_start + 1,
        })
    }

    /// The next token anywhere ahead, or `None` at the end of the input.
    pub fn next(&mut self) -> Option<Token<'a>> {
        self.skip_space();
        self.take_token()
    }

    /// The next token on the current line, or `None` at the end of the line or input (the
    /// newline itself is not consumed).
    #[inline]
    pub fn next_on_line(&mut self) -> Option<Token<'a>> {
        self.skip_inline_space();
        self.take_token()
    }
}

/// Powers of ten that are exact in `f64`.
const EXACT_POWERS_OF_TEN: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Parses a decimal number (`-12.5`, `.0083333`, `3e-4`, `+7`), correctly rounded. Returns
/// `None` for anything that is not a finite number.
#[inline]
pub(super) fn parse_number(text: &[u8]) -> Option<f64> {
    match fast_decimal_prefix(text) {
        Some((value, used)) if used == text.len() => Some(value),
        _ => {
            let value: f64 = std::str::from_utf8(text).ok()?.parse().ok()?;
            value.is_finite().then_some(value)
        }
    }
}

/// The exact fast path for plain decimals of at most 15 digits at the start of `bytes`: the
/// digits form an integer below 2^53 and the divisor is an exact power of ten, so one IEEE
/// division rounds correctly. Returns the value and the bytes it spans, or `None` when the
/// prefix has no digit or more than 15.
#[inline]
fn fast_decimal_prefix(bytes: &[u8]) -> Option<(f64, usize)> {
    let (negative, mut pos) = match bytes.first() {
        Some(b'-') => (true, 1),
        Some(b'+') => (false, 1),
        _ => (false, 0),
    };
    let mut mantissa: u64 = 0;
    let mut digit_count = 0_usize;
    let mut fraction_digits = 0_usize;
    let mut seen_point = false;
    while let Some(&byte) = bytes.get(pos) {
        let digit = byte.wrapping_sub(b'0');
        if digit < 10 {
            mantissa = mantissa.wrapping_mul(10).wrapping_add(u64::from(digit));
            digit_count += 1;
            fraction_digits += usize::from(seen_point);
        } else if byte == b'.' && !seen_point {
            seen_point = true;
        } else {
            break;
        }
        pos += 1;
    }
    if digit_count == 0 || digit_count > 15 {
        return None;
    }
    let magnitude = mantissa as f64 / EXACT_POWERS_OF_TEN[fraction_digits];
    Some((if negative { -magnitude } else { magnitude }, pos))
}

/// One value read by [`Lexer::next_number_on_line`].
pub(super) enum LineValue<'a> {
    /// A finite number within `f32` range (poses are `f32`).
    Number(f64),
    /// A token that is not such a number.
    NotANumber(Token<'a>),
    /// The line (or the input) ends.
    EndOfLine,
}

impl<'a> Lexer<'a> {
    /// The next number on the current line, scanning and converting in one pass for plain
    /// decimals (the motion rows' hot path) and falling back to [`parse_number`] otherwise.
    /// Plain decimals of at most 15 digits are always within `f32` range.
    #[inline]
    pub fn next_number_on_line(&mut self) -> LineValue<'a> {
        self.skip_inline_space();
        let rest = &self.bytes[self.pos..];
        if let Some((value, used)) = fast_decimal_prefix(rest)
            && rest.get(used).is_none_or(|&byte| is_space(byte))
        {
            self.pos += used;
            return LineValue::Number(value);
        }
        match self.take_token() {
            None => LineValue::EndOfLine,
            Some(token) => match parse_number(token.text) {
                Some(value) if value.abs() <= f64::from(f32::MAX) => LineValue::Number(value),
                _ => LineValue::NotANumber(token),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_carry_line_and_column_across_crlf_and_tabs() {
        let mut lexer = Lexer::new(b"HIERARCHY\r\n\tROOT  Hips\n{");
        let t = lexer.next().unwrap();
        assert_eq!((t.text, t.line, t.col), (&b"HIERARCHY"[..], 1, 1));
        let t = lexer.next().unwrap();
        assert_eq!((t.text, t.line, t.col), (&b"ROOT"[..], 2, 2));
        let t = lexer.next_on_line().unwrap();
        assert_eq!((t.text, t.line, t.col), (&b"Hips"[..], 2, 8));
        assert!(lexer.next_on_line().is_none());
        let t = lexer.next().unwrap();
        assert_eq!((t.text, t.line, t.col), (&b"{"[..], 3, 1));
        assert!(lexer.next().is_none());
    }

    #[test]
    fn numbers_parse_exactly_like_std() {
        for text in [
            "0",
            "-0.5",
            ".0083333",
            "0.0417083750417",
            "+12.25",
            "1e-3",
            "-2.5E+2",
            "5.",
            "123456789012345",
            "1234567890123456789",
            "0.000000000000000000001",
        ] {
            let expected: f64 = text.parse().unwrap();
            assert_eq!(parse_number(text.as_bytes()), Some(expected), "{text}");
        }
    }

    #[test]
    fn row_values_take_the_fast_path_or_fall_back() {
        let mut lexer = Lexer::new(b" 1.5\t-2 3e2 .25 12345678901234567 1e39 x7\r\n9");
        let mut got = Vec::new();
        loop {
            match lexer.next_number_on_line() {
                LineValue::Number(v) => got.push(v),
                LineValue::NotANumber(t) => {
                    got.push(f64::NAN);
                    assert!(t.text == b"1e39" || t.text == b"x7", "{:?}", t.text);
                }
                LineValue::EndOfLine => break,
            }
        }
        assert_eq!(
            got[..5],
            [
                1.5,
                -2.0,
                300.0,
                0.25,
                "12345678901234567".parse::<f64>().unwrap()
            ]
        );
        assert!(got[5].is_nan() && got[6].is_nan());
        assert_eq!(got.len(), 7);
        assert_eq!(lexer.position(), (1, 43), "stops before the newline");
    }

    #[test]
    fn non_numbers_are_rejected() {
        for text in [
            "", "-", ".", "1.2.3", "abc", "nan", "inf", "1e999", "0x10", "--1",
        ] {
            assert_eq!(parse_number(text.as_bytes()), None, "{text}");
        }
    }
}
