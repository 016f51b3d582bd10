//! WAV files in and out (hound): 16-bit PCM or 32-bit float, mono or stereo; [`read`] also
//! takes FLAC, Ogg/Vorbis and MP3 ([`crate::decode`], symphonia).

use std::path::Path;

/// Everything that can go wrong with a WAV file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WavError {
    /// Not a readable WAV file (missing, truncated, not RIFF/WAVE, …).
    #[error("{path}: not a readable WAV file: {source}")]
    Read {
        /// The file.
        path: String,
        /// The decoder's reason.
        source: hound::Error,
    },
    /// A format this project does not read.
    #[error(
        "{path}: unsupported WAV format ({format}); allowed: 16-bit PCM or 32-bit float, 1 or 2 channels"
    )]
    Unsupported {
        /// The file.
        path: String,
        /// What it is.
        format: String,
    },
    /// Not a regular file, or larger than [`MAX_FILE_BYTES`]: refused before reading.
    #[error("{path}: {why}")]
    NotAFile {
        /// The path.
        path: String,
        /// What it is instead.
        why: String,
    },
    /// A FLAC, Ogg or MP3 file (or a WAV in another encoding) that does not decode.
    #[error("{path}: {why}")]
    Decode {
        /// The file.
        path: String,
        /// Why.
        why: String,
    },
    /// Writing failed.
    #[error("{path}: cannot write WAV: {source}")]
    Write {
        /// The file.
        path: String,
        /// Why.
        source: hound::Error,
    },
}

/// The largest recording or clip file read: 2 GiB.
pub const MAX_FILE_BYTES: u64 = 2 << 30;

/// The most frames a recording or clip may hold: 2²⁸, about 1 h 41 min at 44.1 kHz. Read
/// mixed to mono, they take at most 1 GiB of f32 samples (2 GiB while the listener copies them),
/// whatever the file's own encoding.
pub const MAX_FRAMES: u64 = 1 << 28;

/// Sample format of a written file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SampleFormat {
    /// 16-bit integer PCM.
    Pcm16,
    /// 32-bit IEEE float.
    Float32,
}

/// Audio in memory: interleaved samples in [-1, 1].
#[derive(Debug, Clone, PartialEq)]
pub struct Audio {
    /// Samples per second.
    pub sample_rate: u32,
    /// 1 or 2.
    pub channels: u16,
    /// Interleaved samples.
    pub samples: Vec<f32>,
}

impl Audio {
    /// Mono audio.
    pub fn mono(sample_rate: u32, samples: Vec<f32>) -> Self {
        Self {
            sample_rate,
            channels: 1,
            samples,
        }
    }

    /// The channels mixed down to mono.
    pub fn to_mono(&self) -> Vec<f32> {
        let c = self.channels.max(1) as usize;
        self.samples
            .chunks(c)
            .map(|f| f.iter().sum::<f32>() / c as f32)
            .collect()
    }

    /// The samples as mono: borrowed when there is one channel, mixed down otherwise.
    ///
    /// ```
    /// let a = motifs_audio::wav::Audio::mono(8000, vec![0.5, -0.5]);
    /// assert!(matches!(a.mono_samples(), std::borrow::Cow::Borrowed(_)));
    /// ```
    pub fn mono_samples(&self) -> std::borrow::Cow<'_, [f32]> {
        if self.channels <= 1 {
            std::borrow::Cow::Borrowed(&self.samples)
        } else {
            std::borrow::Cow::Owned(self.to_mono())
        }
    }

    /// The channels mixed down to mono, without a copy when there is one channel.
    ///
    /// ```
    /// let a = motifs_audio::wav::Audio::mono(8000, vec![0.5, -0.5]);
    /// assert_eq!(a.into_mono(), vec![0.5, -0.5]);
    /// ```
    pub fn into_mono(self) -> Vec<f32> {
        if self.channels <= 1 {
            self.samples
        } else {
            self.to_mono()
        }
    }

    /// Duration, s.
    pub fn duration_s(&self) -> f64 {
        self.samples.len() as f64 / self.channels.max(1) as f64 / self.sample_rate as f64
    }
}

/// Encode `audio` as WAV bytes.
///
/// ```
/// use motifs_audio::wav::{Audio, SampleFormat, encode, decode};
/// let a = Audio::mono(8000, vec![0.0, 0.5, -0.5, 0.25]);
/// for f in [SampleFormat::Pcm16, SampleFormat::Float32] {
///     let back = decode(&encode(&a, f).unwrap(), "mem").unwrap();
///     assert_eq!((back.sample_rate, back.channels, back.samples.len()), (8000, 1, 4));
///     assert!((back.samples[1] - 0.5).abs() < 1e-4);
/// }
/// ```
///
/// # Errors
/// An encoder failure.
pub fn encode(audio: &Audio, format: SampleFormat) -> Result<Vec<u8>, WavError> {
    let spec = hound::WavSpec {
        channels: audio.channels,
        sample_rate: audio.sample_rate,
        bits_per_sample: match format {
            SampleFormat::Pcm16 => 16,
            SampleFormat::Float32 => 32,
        },
        sample_format: match format {
            SampleFormat::Pcm16 => hound::SampleFormat::Int,
            SampleFormat::Float32 => hound::SampleFormat::Float,
        },
    };
    let fail = |source| WavError::Write {
        path: "memory".into(),
        source,
    };
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut w = hound::WavWriter::new(&mut buf, spec).map_err(fail)?;
        for &s in &audio.samples {
            match format {
                SampleFormat::Pcm16 => w
                    .write_sample((s.clamp(-1.0, 1.0) * 32767.0).round() as i16)
                    .map_err(fail)?,
                SampleFormat::Float32 => w.write_sample(s).map_err(fail)?,
            }
        }
        w.finalize().map_err(fail)?;
    }
    Ok(buf.into_inner())
}

/// Decode WAV bytes; `name` is used in messages.
///
/// # Errors
/// Malformed data or an unsupported format.
pub fn decode(bytes: &[u8], name: &str) -> Result<Audio, WavError> {
    let reader =
        hound::WavReader::new(std::io::Cursor::new(bytes)).map_err(|source| WavError::Read {
            path: name.into(),
            source,
        })?;
    let spec = reader.spec();
    let unsupported = || WavError::Unsupported {
        path: name.into(),
        format: format!(
            "{} channels, {}-bit {:?}",
            spec.channels, spec.bits_per_sample, spec.sample_format
        ),
    };
    if !(1..=2).contains(&spec.channels) {
        return Err(unsupported());
    }
    let read_err = |source| WavError::Read {
        path: name.into(),
        source,
    };
    let samples: Vec<f32> = match (spec.sample_format, spec.bits_per_sample) {
        (hound::SampleFormat::Int, 16) => reader
            .into_samples::<i16>()
            .map(|s| s.map(|v| v as f32 / 32768.0))
            .collect::<Result<_, _>>()
            .map_err(read_err)?,
        (hound::SampleFormat::Float, 32) => reader
            .into_samples::<f32>()
            .collect::<Result<_, _>>()
            .map_err(read_err)?,
        _ => return Err(unsupported()),
    };
    Ok(Audio {
        sample_rate: spec.sample_rate,
        channels: spec.channels,
        samples,
    })
}

/// Read an audio file: WAV (hound), else FLAC, Ogg/Vorbis or MP3 (symphonia, feature `decode`,
/// on by default). A 16-bit or float
/// WAV streams from the file mixed to mono (the samples the listener and the clips use), its
/// length checked against [`MAX_FRAMES`] from its header before a sample is read.
///
/// # Errors
/// As [`decode`] and `decode::decode` (feature `decode`), the file cannot be read, or it is longer than
/// [`MAX_FRAMES`].
pub fn read(path: &Path) -> Result<Audio, WavError> {
    let name = path.display().to_string();
    // A FIFO would block for ever, a device would stream without end: look before reading.
    let refuse = |why: String| WavError::NotAFile {
        path: name.clone(),
        why,
    };
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => return Err(refuse("is a folder, not a WAV file".into())),
        Ok(m) if !m.is_file() => {
            return Err(refuse(
                "is not a regular file (a device or a FIFO): allowed a WAV file".into(),
            ));
        }
        Ok(m) if m.len() > MAX_FILE_BYTES => {
            return Err(refuse(format!(
                "is {} bytes: allowed at most {MAX_FILE_BYTES} (about 3 hours of 44.1 kHz stereo 16-bit)",
                m.len()
            )));
        }
        _ => {}
    }
    if let Some(audio) = read_wav_streaming(path, &name)? {
        return Ok(audio);
    }
    let bytes = std::fs::read(path).map_err(|e| WavError::Read {
        path: name.clone(),
        source: hound::Error::IoError(e),
    })?;
    let audio = match decode(&bytes, &name) {
        // Not RIFF/WAVE, or a WAV encoding hound does not read (24-bit, 8-bit, …): symphonia.
        #[cfg(feature = "decode")]
        Err(WavError::Read { .. } | WavError::Unsupported { .. })
            if !looks_like_16_or_32_bit_wav(&bytes) =>
        {
            crate::decode::decode(&bytes, &name)
        }
        other => other,
    }?;
    let frames = audio.samples.len() as u64 / u64::from(audio.channels.max(1));
    if frames > MAX_FRAMES {
        return Err(too_long(&name, frames, audio.sample_rate));
    }
    Ok(audio)
}

fn too_long(name: &str, frames: u64, rate: u32) -> WavError {
    WavError::NotAFile {
        path: name.into(),
        why: format!(
            "holds {frames} frames ({:.0} s at {rate} Hz): allowed at most {MAX_FRAMES} (about 1 h 41 min at 44.1 kHz): cut it into takes",
            frames as f64 / f64::from(rate.max(1))
        ),
    }
}

/// A 16-bit or float WAV read from the file as it streams, mixed to mono as it comes, its length
/// checked from the header before a sample is read: memory is 4 bytes per frame, never the
/// file and its samples at once. `None`: not a WAV hound reads (another container or encoding).
fn read_wav_streaming(path: &Path, name: &str) -> Result<Option<Audio>, WavError> {
    let io = |e: std::io::Error| WavError::Read {
        path: name.into(),
        source: hound::Error::IoError(e),
    };
    use std::io::{Read, Seek};
    let mut file = std::fs::File::open(path).map_err(io)?;
    let mut head = Vec::with_capacity(36);
    (&mut file).take(36).read_to_end(&mut head).map_err(io)?;
    if !looks_like_16_or_32_bit_wav(&head) {
        return Ok(None);
    }
    file.rewind().map_err(io)?;
    let file = std::io::BufReader::new(file);
    let read_err = |source| WavError::Read {
        path: name.into(),
        source,
    };
    let reader = hound::WavReader::new(file).map_err(read_err)?;
    let spec = reader.spec();
    if !(1..=2).contains(&spec.channels) {
        return Err(WavError::Unsupported {
            path: name.into(),
            format: format!(
                "{} channels, {}-bit {:?}",
                spec.channels, spec.bits_per_sample, spec.sample_format
            ),
        });
    }
    let frames = u64::from(reader.duration());
    if frames > MAX_FRAMES {
        return Err(too_long(name, frames, spec.sample_rate));
    }
    let channels = usize::from(spec.channels);
    let mut mono = Vec::with_capacity(frames as usize);
    let mut frame = 0.0f32;
    let mut k = 0;
    let mut push = |v: f32| {
        frame += v;
        k += 1;
        if k == channels {
            mono.push(frame / channels as f32);
            frame = 0.0;
            k = 0;
        }
    };
    match (spec.sample_format, spec.bits_per_sample) {
        (hound::SampleFormat::Int, 16) => {
            for s in reader.into_samples::<i16>() {
                push(f32::from(s.map_err(read_err)?) / 32768.0);
            }
        }
        (hound::SampleFormat::Float, 32) => {
            for s in reader.into_samples::<f32>() {
                push(s.map_err(read_err)?);
            }
        }
        _ => return Ok(None),
    }
    Ok(Some(Audio {
        sample_rate: spec.sample_rate,
        channels: 1,
        samples: mono,
    }))
}

/// Whether hound's refusal is final: a RIFF/WAVE file whose format hound reads would have
/// decoded, so only other containers and encodings go on to symphonia.
fn looks_like_16_or_32_bit_wav(bytes: &[u8]) -> bool {
    bytes.len() >= 36
        && &bytes[0..4] == b"RIFF"
        && &bytes[8..12] == b"WAVE"
        && matches!(u16::from_le_bytes([bytes[34], bytes[35]]), 16 | 32)
}
