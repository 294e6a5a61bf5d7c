//! Reading the figures inlined in a report: decoded, with their drawn pixels counted.

use base64::Engine as _;

/// How many of the pixels of a decoded PNG (`bytes`) are drawn (any colour channel
/// below 250), and how many there are.
pub fn drawn_pixels(bytes: &[u8]) -> (usize, usize) {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let px = &buf[..info.buffer_size()];
    let drawn = px
        .chunks(channels)
        .filter(|p| p.iter().take(3).any(|&v| v < 250))
        .count();
    (drawn, px.len() / channels)
}

/// Every PNG inlined in `html` (`<img alt=NAME src="data:image/png;base64,...">`): its
/// name, how many pixels are drawn (any colour channel below 250: not the white
/// background) and how many there are.
pub fn figures(html: &str) -> Vec<(String, usize, usize)> {
    let mut out = Vec::new();
    for part in html.split("<img alt=\"").skip(1) {
        let name = part[..part.find('"').unwrap()].to_string();
        let b64 = part.split("base64,").nth(1).unwrap();
        let b64 = &b64[..b64.find('"').unwrap()];
        let bytes = base64::engine::general_purpose::STANDARD
            .decode(b64)
            .unwrap();
        let (drawn, total) = drawn_pixels(&bytes);
        out.push((name, drawn, total));
    }
    out
}
