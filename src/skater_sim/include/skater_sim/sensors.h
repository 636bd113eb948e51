// The rig's sensors as the interface box sees them: joint potentiometers through a 12-bit ADC
// (gain and offset error, noise, quantisation, stuck/disconnected faults) and the free joint's
// optical encoder (quadrature counts, glitch fault). Parameters are assumptions (doc/sim.md):
// the memo says only "potentiometers directly on the joints" and "an optical encoder".
#pragma once

#include <cstdint>
#include <random>
#include <string>

namespace skater_sim
{
/// One joint potentiometer + ADC. Nominal map: counts = (psi - zero_angle) / range * (2^bits - 1).
struct PotParams
{
  int adc_bits = 12;          ///< ADC resolution [bits]
  double zero_angle = 0.2;    ///< joint angle at count 0, nominal [rad]
  double range = 5.93;        ///< electrical travel mapped onto full scale, nominal (340 deg) [rad]
  double gain_error = 0.0;    ///< relative scale error of this pot (e.g. 0.015 = +1.5 %)
  double offset_error = 0.0;  ///< offset error [counts]
  double noise_counts = 0.0;  ///< white noise standard deviation [counts]

  /// @param key prefix for messages, e.g. "sensors/pot1". @throw std::invalid_argument.
  void validate(const std::string& key) const;
};

/// The free joint's optical encoder (quadrature decoded in the box).
struct EncoderParams
{
  int counts_per_rev = 2000;  ///< 500 lines x 4 (quadrature) [counts/rev]
  /// @throw std::invalid_argument naming key.
  void validate(const std::string& key) const;
};

enum class PotFault : uint8_t
{
  kNone = 0,
  kStuck = 1,         ///< holds the last reading
  kDisconnected = 2,  ///< open wiper pulled to ground: reads 0
};

/// A potentiometer channel with its own fault state (no allocation per sample).
class Pot
{
public:
  explicit Pot(const PotParams& p = PotParams()) : p_(p)
  {
  }
  /// Raw ADC counts [0, 2^bits - 1] for joint angle psi [rad]; draws noise from rng.
  uint16_t sample(double psi, std::mt19937_64& rng);
  /// Noise-free, error-free expected counts (real-valued) for psi [rad] with this pot's errors.
  double expected(double psi) const;
  /// Nominal inverse map the driver would use without calibration: counts -> rad.
  double nominalAngle(double counts) const;
  void setFault(PotFault f)
  {
    fault_ = f;
  }
  PotFault fault() const
  {
    return fault_;
  }
  const PotParams& params() const
  {
    return p_;
  }

private:
  PotParams p_;
  PotFault fault_ = PotFault::kNone;
  uint16_t last_ = 0;
  std::normal_distribution<double> noise_{ 0.0, 1.0 };
};

/// Optical encoder: count = floor(psi3 * cpr / 2 pi) + offset (box counter, reset at power-up).
class Encoder
{
public:
  explicit Encoder(const EncoderParams& p = EncoderParams()) : p_(p)
  {
  }
  /// Continuous count (the box's 64-bit counter; the frame carries its low bits) for psi3 [rad].
  int64_t count(double psi3) const;
  /// Box power-up / reset: the counter restarts from 0 at the present angle.
  void zeroAt(double psi3);
  /// Encoder glitch: the decoder gains (or loses) n counts permanently (a missed/extra edge).
  void glitch(int64_t n)
  {
    glitch_ += n;
  }
  const EncoderParams& params() const
  {
    return p_;
  }

private:
  EncoderParams p_;
  int64_t zero_ = 0;
  int64_t glitch_ = 0;
};

}  // namespace skater_sim
