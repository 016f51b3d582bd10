//! Recordings and clips in FLAC, Ogg/Vorbis and MP3 (and WAV in encodings hound does not read),
//! decoded by symphonia into the same [`Audio`] as a WAV file: interleaved samples in [-1, 1] at
//! the file's own rate; more than two channels are mixed down to mono.

use crate::wav::{Audio, WavError};
use symphonia::core::audio::SampleBuffer;
use symphonia::core::codecs::DecoderOptions;
use symphonia::core::errors::Error;
use symphonia::core::formats::FormatOptions;
use symphonia::core::io::MediaSourceStream;
use symphonia::core::meta::MetadataOptions;
use symphonia::core::probe::Hint;

/// Decode the bytes of an audio file; `name` (its path) is used in messages and its extension
/// as a hint of the format.
///
/// # Errors
/// A format symphonia does not know, no audio track, or data that does not decode.
pub fn decode(bytes: &[u8], name: &str) -> Result<Audio, WavError> {
    let fail = |why: String| WavError::Decode {
        path: name.into(),
        why,
    };
    if let Some(why) = riff_fault(bytes) {
        return Err(fail(why));
    }
    let mut hint = Hint::new();
    if let Some(ext) = std::path::Path::new(name)
        .extension()
        .and_then(|e| e.to_str())
    {
        hint.with_extension(ext);
    }
    let source = MediaSourceStream::new(
        Box::new(std::io::Cursor::new(bytes.to_vec())),
        Default::default(),
    );
    let probed = symphonia::default::get_probe()
        .format(
            &hint,
            source,
            &FormatOptions::default(),
            &MetadataOptions::default(),
        )
        .map_err(|e| {
            fail(format!(
                "not a readable audio file ({e}): allowed WAV, FLAC, Ogg/Vorbis or MP3"
            ))
        })?;
    let mut format = probed.format;
    let track = format
        .default_track()
        .ok_or_else(|| fail("has no audio track".into()))?;
    let track_id = track.id;
    let rate = track
        .codec_params
        .sample_rate
        .ok_or_else(|| fail("its audio track has no sample rate".into()))?;
    let mut decoder = symphonia::default::get_codecs()
        .make(&track.codec_params, &DecoderOptions::default())
        .map_err(|e| fail(format!("its codec cannot be decoded: {e}")))?;
    let (mut samples, mut channels) = (Vec::new(), 0usize);
    loop {
        let packet = match format.next_packet() {
            Ok(p) => p,
            Err(Error::IoError(e)) if e.kind() == std::io::ErrorKind::UnexpectedEof => break,
            Err(Error::ResetRequired) => break,
            Err(e) => return Err(fail(format!("cannot read its packets: {e}"))),
        };
        if packet.track_id() != track_id {
            continue;
        }
        match decoder.decode(&packet) {
            Ok(buffer) => {
                let spec = *buffer.spec();
                channels = spec.channels.count();
                let mut interleaved = SampleBuffer::<f32>::new(buffer.capacity() as u64, spec);
                interleaved.copy_interleaved_ref(buffer);
                samples.extend_from_slice(interleaved.samples());
            }
            // A damaged packet: skip it, as players do.
            Err(Error::DecodeError(_)) => continue,
            Err(e) => return Err(fail(format!("cannot decode it: {e}"))),
        }
    }
    if samples.is_empty() || channels == 0 {
        return Err(fail("holds no audio samples".into()));
    }
    let audio = Audio {
        sample_rate: rate,
        channels: channels.min(2) as u16,
        samples,
    };
    Ok(if channels > 2 {
        let mono = Audio {
            channels: channels as u16,
            ..audio
        }
        .to_mono();
        Audio {
            sample_rate: rate,
            channels: 1,
            samples: mono,
        }
    } else {
        audio
    })
}

/// A RIFF/WAVE header the decoder would not survive (it panics on a sample rate of 0): its
/// `fmt ` chunk's sample rate and channels must not be 0.
fn riff_fault(bytes: &[u8]) -> Option<String> {
    if bytes.len() < 12 || &bytes[0..4] != b"RIFF" || &bytes[8..12] != b"WAVE" {
        return None;
    }
    let mut at = 12;
    while at + 8 <= bytes.len() {
        let id = &bytes[at..at + 4];
        let size = u32::from_le_bytes([bytes[at + 4], bytes[at + 5], bytes[at + 6], bytes[at + 7]])
            as usize;
        if id == b"fmt " {
            let body = bytes.get(at + 8..at + 8 + size.min(16))?;
            if body.len() < 8 {
                return Some("its fmt chunk is shorter than a WAV header's 16 bytes".into());
            }
            let channels = u16::from_le_bytes([body[2], body[3]]);
            let rate = u32::from_le_bytes([body[4], body[5], body[6], body[7]]);
            if channels == 0 {
                return Some("its header says 0 channels".into());
            }
            if rate == 0 {
                return Some("its header says a sample rate of 0 Hz: allowed a rate > 0".into());
            }
            return None;
        }
        at = at.checked_add(8 + size + size % 2)?;
    }
    None
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_wav_header_at_rate_0_is_refused_before_decoding() {
        let mut wav = b"RIFF\0\0\0\0WAVEfmt \x10\0\0\0\x01\0\x01\0\0\0\0\0".to_vec();
        wav.extend_from_slice(&[0; 8]);
        let err = super::decode(&wav, "r0.wav").unwrap_err().to_string();
        assert!(err.contains("sample rate of 0 Hz"), "{err}");
    }
}
