//! A small deterministic mutator for the short run on the stable compiler: bit flips, bytes
//! set to edge values, insertions and deletions, chunks duplicated or spliced in from another
//! seed, numbers replaced by edge numbers, and format tokens inserted. Not coverage-guided
//! (libFuzzer is, under `make fuzz`); it reaches the error paths seeds alone never take.

/// xorshift64*: the same sequence on every machine.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 { 0 } else { (self.next() % n as u64) as usize }
    }
}

const NUMBERS: &[&str] = &["0", "-1", "1e308", "-1e308", "1e-320", "nan", "inf", "4294967295", "18446744073709551616", "65535", "0.9", "-0", "1e9", "2147483648", "255", "3"];
const TOKENS: &[&str] = &[
    "{", "}", "[", "]", "\"", ",", ":", "\n", " ", "é", "\u{0}", "ROOT x\n", "JOINT j\n{\n", "End Site\n", "OFFSET 0 0 1e9\n",
    "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n", "MOTION\n", "Frames: ", "begin\n", "end\n", "dof rx ry rz\n",
    ":bonedata\n", ":hierarchy\n", "element vertex ", "property list uchar int vertex_indices\n", "end_header\n", "facet normal 0 0 0\n",
    "vertex ", "f 1 2 3\n", "v 0 0 0\n", "\"format\"", "\"version\"", "null", "true", "<", "/>", "</", "\"Position", "\"Start Time\"",
];

/// One mutation of `seed`; `other` is another seed to splice from.
pub fn mutate(seed: &[u8], other: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut d = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let n = d.len();
        match rng.below(9) {
            0 if n > 0 => {
                let i = rng.below(n);
                d[i] ^= 1 << rng.below(8);
            }
            1 if n > 0 => {
                let i = rng.below(n);
                d[i] = [0u8, 0xff, 0x7f, 0x80, b'-', b'.', b'9', 0xc3][rng.below(8)];
            }
            2 => {
                let i = rng.below(n + 1);
                d.insert(i, rng.next() as u8);
            }
            3 if n > 0 => {
                let i = rng.below(n);
                let len = 1 + rng.below((n - i).min(64));
                d.drain(i..i + len);
            }
            4 if n > 0 => {
                let i = rng.below(n);
                let len = 1 + rng.below((n - i).min(256));
                let chunk = d[i..i + len].to_vec();
                let at = rng.below(d.len() + 1);
                d.splice(at..at, chunk);
            }
            5 if !other.is_empty() => {
                let i = rng.below(other.len());
                let len = 1 + rng.below((other.len() - i).min(256));
                let at = rng.below(n + 1);
                let end = (at + rng.below(64)).min(n);
                d.splice(at..end, other[i..i + len].iter().copied());
            }
            6 => replace_number(&mut d, rng),
            7 => {
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                let at = rng.below(n + 1);
                d.splice(at..at, t.iter().copied());
            }
            _ if n > 0 => {
                // Truncate: files cut short are the commonest real damage.
                d.truncate(rng.below(n));
            }
            _ => {}
        }
    }
    d
}

fn replace_number(d: &mut Vec<u8>, rng: &mut Rng) {
    let starts: Vec<usize> = (0..d.len()).filter(|&i| d[i].is_ascii_digit() && (i == 0 || !d[i - 1].is_ascii_digit())).collect();
    if starts.is_empty() {
        return;
    }
    let s = starts[rng.below(starts.len())];
    let e = (s..d.len()).find(|&i| !(d[i].is_ascii_digit() || d[i] == b'.' || d[i] == b'e' || d[i] == b'-')).unwrap_or(d.len());
    d.splice(s..e, NUMBERS[rng.below(NUMBERS.len())].bytes());
}
