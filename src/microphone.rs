//! Microphone capture with cpal (feature `microphone`): `mimic live CONFIG --microphone` reads
//! the default input device instead of standard input. Every callback's frames are mixed to
//! mono, resampled to the config's `teacher.pcm_rate_hz` by linear interpolation and handed on
//! as the 16-bit little-endian PCM a pipe would carry, so the learner reads the microphone
//! exactly as it reads `sox -d … -t raw -` (the path CI tests).

use crate::error::{MimicError, Result};
use cpal::traits::{DeviceTrait, HostTrait, StreamTrait};
use std::io::Read;
use std::sync::mpsc::{Receiver, Sender, channel};

fn fail(message: String) -> MimicError {
    MimicError::Flag {
        flag: "--microphone",
        message,
    }
}

/// The default input device as a stream of 16-bit mono PCM at `rate_hz`.
///
/// # Errors
/// No input device, no usable configuration, a stream that cannot start.
pub fn open(rate_hz: f64) -> Result<Box<dyn Read + Send>> {
    let (bytes, rx) = channel::<Vec<u8>>();
    let (ready, started) = channel::<std::result::Result<(), String>>();
    // The stream lives on a thread of its own (a cpal stream need not be Send).
    std::thread::spawn(move || match start(rate_hz, bytes) {
        Ok(stream) => {
            let _ = ready.send(Ok(()));
            let _keep = stream;
            loop {
                std::thread::park();
            }
        }
        Err(e) => {
            let _ = ready.send(Err(e));
        }
    });
    match started.recv() {
        Ok(Ok(())) => Ok(Box::new(Chunks {
            rx,
            chunk: Vec::new(),
            at: 0,
        })),
        Ok(Err(e)) => Err(fail(e)),
        Err(_) => Err(fail("the capture thread stopped".into())),
    }
}

fn start(rate_hz: f64, bytes: Sender<Vec<u8>>) -> std::result::Result<cpal::Stream, String> {
    let device = cpal::default_host().default_input_device().ok_or(
        "no audio input device found (is a microphone or an ALSA/PulseAudio source available?)",
    )?;
    let config = device
        .default_input_config()
        .map_err(|e| format!("the input device has no usable configuration: {e}"))?;
    let channels = usize::from(config.channels()).max(1);
    let step = f64::from(config.sample_rate()) / rate_hz;
    let mut resampler = Resampler {
        step,
        pos: 0.0,
        last: 0.0,
    };
    let err = |e| crate::console::warn(&format!("mimic live: microphone: {e}"));
    let stream = match config.sample_format() {
        cpal::SampleFormat::F32 => device.build_input_stream::<f32, _, _>(
            config.into(),
            move |data, _| {
                let _ = bytes.send(resampler.take(data.chunks(channels).map(mean)));
            },
            err,
            None,
        ),
        cpal::SampleFormat::I16 => device.build_input_stream::<i16, _, _>(
            config.into(),
            move |data, _| {
                let mono = data.chunks(channels).map(|f| {
                    f.iter().map(|&s| f32::from(s) / 32768.0).sum::<f32>() / f.len() as f32
                });
                let _ = bytes.send(resampler.take(mono));
            },
            err,
            None,
        ),
        other => {
            return Err(format!(
                "the input device delivers {other:?} samples: f32 or i16 needed"
            ));
        }
    }
    .map_err(|e| format!("cannot open the input stream: {e}"))?;
    stream
        .play()
        .map_err(|e| format!("cannot start capture: {e}"))?;
    Ok(stream)
}

fn mean(frame: &[f32]) -> f32 {
    frame.iter().sum::<f32>() / frame.len() as f32
}

/// Linear-interpolation resampling across callbacks.
struct Resampler {
    step: f64,
    pos: f64,
    last: f32,
}

impl Resampler {
    /// One callback's mono samples. `pos` is where the next output sample falls, counted in
    /// input samples from this callback's first (the previous callback's last is at −1).
    fn take(&mut self, input: impl Iterator<Item = f32>) -> Vec<u8> {
        let mut out = Vec::new();
        let mut consumed = 0usize;
        for (k, s) in input.enumerate() {
            consumed = k + 1;
            // Output samples between the previous input sample (at k − 1) and this one (at k).
            while self.pos <= k as f64 {
                let f = (self.pos - (k as f64 - 1.0)).clamp(0.0, 1.0) as f32;
                let v = self.last * (1.0 - f) + s * f;
                let q = (v.clamp(-1.0, 1.0) * 32767.0) as i16;
                out.extend_from_slice(&q.to_le_bytes());
                self.pos += self.step;
            }
            self.last = s;
        }
        self.pos -= consumed as f64;
        out
    }
}

/// The captured bytes as a `Read`.
struct Chunks {
    rx: Receiver<Vec<u8>>,
    chunk: Vec<u8>,
    at: usize,
}

impl Read for Chunks {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        while self.at >= self.chunk.len() {
            match self.rx.recv() {
                Ok(c) => {
                    self.chunk = c;
                    self.at = 0;
                }
                Err(_) => return Ok(0),
            }
        }
        let n = buf.len().min(self.chunk.len() - self.at);
        buf[..n].copy_from_slice(&self.chunk[self.at..self.at + n]);
        self.at += n;
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn resampling_halves_the_rate_across_callbacks() {
        let mut r = super::Resampler {
            step: 2.0,
            pos: 0.0,
            last: 0.0,
        };
        let ramp: Vec<f32> = (0..10).map(|k| k as f32 / 100.0).collect();
        let mut out = r.take(ramp[..5].iter().copied());
        out.extend(r.take(ramp[5..].iter().copied()));
        let samples: Vec<i16> = out
            .chunks(2)
            .map(|b| i16::from_le_bytes([b[0], b[1]]))
            .collect();
        let want: Vec<i16> = [0.0f32, 0.02, 0.04, 0.06, 0.08]
            .iter()
            .map(|v| (v * 32767.0) as i16)
            .collect();
        assert_eq!(samples, want);
    }
}
