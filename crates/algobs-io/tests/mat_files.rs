//! MAT-files as MATLAB writes them: every numeric class in its smallest storage type (an int32
//! scalar stored in a small data element beside the data), compressed variables, structs
//! (`s.t`), matrix columns (`data:2`), and the hint for v7.3 files.

use algobs_io::read::{parse_mat, Columns, Log};
use std::io::Write;

fn element(kind: u32, data: &[u8]) -> Vec<u8> {
    let mut v = Vec::new();
    if data.len() <= 4 && kind != 14 {
        // Small data element, as MATLAB writes short names and scalars.
        v.extend((kind | (data.len() as u32) << 16).to_le_bytes());
        v.extend(data);
        v.resize(8, 0);
        return v;
    }
    v.extend(kind.to_le_bytes());
    v.extend((data.len() as u32).to_le_bytes());
    v.extend(data);
    while v.len() % 8 != 0 {
        v.push(0);
    }
    v
}

/// A miMATRIX element: class, dimensions, name, then `rest` (the data subelements).
fn matrix(name: &str, class: u32, dims: &[i32], rest: &[u8]) -> Vec<u8> {
    let mut body = element(6, &[class.to_le_bytes(), 0u32.to_le_bytes()].concat());
    let d: Vec<u8> = dims.iter().flat_map(|x| x.to_le_bytes()).collect();
    body.extend(element(5, &d));
    body.extend(element(1, name.as_bytes()));
    body.extend(rest);
    element(14, &body)
}

fn doubles(name: &str, dims: &[i32], x: &[f64]) -> Vec<u8> {
    let data: Vec<u8> = x.iter().flat_map(|v| v.to_le_bytes()).collect();
    matrix(name, 6, dims, &element(9, &data))
}

fn file(elements: &[Vec<u8>]) -> Vec<u8> {
    let mut h = b"MATLAB 5.0 MAT-file, written by the algobs tests".to_vec();
    h.resize(116, b' ');
    h.extend([0u8; 8]);
    h.extend([0x00, 0x01, b'I', b'M']);
    for e in elements {
        h.extend(e);
    }
    h
}

fn compressed(e: &[u8]) -> Vec<u8> {
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
    z.write_all(e).unwrap();
    let z = z.finish().unwrap();
    let mut v = 15u32.to_le_bytes().to_vec();
    v.extend((z.len() as u32).to_le_bytes());
    v.extend(z);
    v
}

fn cols(t: &str, p: &str, u: &str) -> Columns {
    Columns {
        time: t.into(),
        position: p.into(),
        input: u.into(),
        ..Columns::default()
    }
}

const N: usize = 20;

fn series() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..N).map(|k| k as f64 * 1e-3).collect();
    let p: Vec<f64> = t.iter().map(|x| x * x).collect();
    let u: Vec<f64> = t.iter().map(|x| 1.0 + x).collect();
    (t, p, u)
}

fn expect(log: &Log) {
    let (t, p, u) = series();
    assert_eq!((&log.t, &log.position, &log.input), (&t, &p, &u));
}

#[test]
fn an_int32_scalar_and_integer_classes_beside_the_data() {
    let (t, p, u) = series();
    let n = N as i32;
    // int32 class, value 7 stored as one byte (miUINT8) in a small data element.
    let scalar = matrix("count", 12, &[1, 1], &element(2, &[7]));
    // An int16 input of whole numbers, stored as miINT16.
    let ints: Vec<u8> = (0..N as i16).flat_map(|k| k.to_le_bytes()).collect();
    let int_input = matrix("u16", 10, &[n, 1], &element(3, &ints));
    let bytes = file(&[
        scalar,
        doubles("t", &[n, 1], &t),
        compressed(&doubles("position", &[1, n], &p)),
        doubles("input", &[n, 1], &u),
        int_input,
    ]);
    expect(&parse_mat("log.mat", &bytes, &cols("t", "position", "input")).unwrap());
    let log = parse_mat("log.mat", &bytes, &cols("t", "position", "u16")).unwrap();
    assert_eq!(log.input, (0..N).map(|k| k as f64).collect::<Vec<_>>());
}

#[test]
fn struct_fields_and_matrix_columns() {
    let (t, p, u) = series();
    let n = N as i32;
    // s.t, s.x.position (nested), s.u.
    let inner = {
        let mut rest = element(5, &8i32.to_le_bytes());
        rest.extend(element(1, b"position"));
        rest.extend(doubles("", &[n, 1], &p));
        matrix("", 2, &[1, 1], &rest)
    };
    let mut rest = element(5, &8i32.to_le_bytes());
    let mut names = Vec::new();
    for f in ["t", "x", "u"] {
        let mut b = f.as_bytes().to_vec();
        b.resize(8, 0);
        names.extend(b);
    }
    rest.extend(element(1, &names));
    rest.extend(doubles("", &[n, 1], &t));
    rest.extend(inner);
    rest.extend(doubles("", &[n, 1], &u));
    let s = matrix("s", 2, &[1, 1], &rest);
    let data: Vec<f64> = [t.clone(), p.clone(), u.clone()].concat();
    let bytes = file(&[compressed(&s), doubles("data", &[n, 3], &data)]);
    expect(&parse_mat("log.mat", &bytes, &cols("s.t", "s.x.position", "s.u")).unwrap());
    expect(&parse_mat("log.mat", &bytes, &cols("data:1", "data:2", "data:3")).unwrap());
    let e = parse_mat("log.mat", &bytes, &cols("data:1", "data", "data:4"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("pick a column with 'data:1' to 'data:3'"), "{e}");
    let e = parse_mat("log.mat", &bytes, &cols("s.t", "s.q", "s.u"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("s.x.position") && e.contains("s.t"), "{e}");
    let e = parse_mat("log.mat", &bytes, &cols("data:1", "data:2", "data:4"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("no column 4"), "{e}");
}

#[test]
fn a_v73_file_is_told_to_save_with_v7() {
    let mut b =
        b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Mon Jan  1 HDF5 schema 1.00 ."
            .to_vec();
    b.resize(512, b' ');
    b.extend(b"\x89HDF\r\n\x1a\n");
    b.resize(2048, 0);
    let e = parse_mat("log.mat", &b, &Columns::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("v7.3") && e.contains("'-v7'"), "{e}");
}

#[test]
fn hostile_sizes_are_errors_not_panics() {
    let (t, _, _) = series();
    let good = file(&[doubles("t", &[N as i32, 1], &t)]);
    for cut in 129..good.len() {
        let mut b = good[..cut].to_vec();
        // Also lie about the sizes inside.
        if cut > 140 {
            b[cut - 5] ^= 0x7f;
        }
        let _ = parse_mat("log.mat", &b, &Columns::default());
    }
}
