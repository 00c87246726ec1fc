// Fuzz target: the MAVLink v2/v1 parser (hal/mavlink/parser.hpp;
// docs/mavlink.md). Input: byte 0 the configuration (bit 0: v1 refused,
// bit 1: the signing key of the reference's signed golden frame, bit 2:
// signed frames required, bit 3: the stream cut into datagrams of byte 1
// + 1 bytes, flush() after each, bit 4: every candidate's checksum, and
// with the key its signature, made right before parsing, so that mutated
// frames get past the CRC), then the byte stream.
// Contract checked, for every frame handed up:
//   - it is the bytes of the stream at its stream_offset: magic, header
//     fields, payload (zero-extended past payload_size), wire_size;
//   - its message id is known, a v1 length is within [base, full], its
//     checksum over those bytes holds (CRC_EXTRA from the message table);
//     with a key a signed frame's signature holds, and with
//     require_signed it is signed;
//   - frames do not overlap and come in stream order;
// and at the end of the stream (after flush()): nothing is held, the
// counters count the frames handed up, and every byte is either in a
// frame or counted as discarded.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "hal/mavlink/crc.hpp"
#include "hal/mavlink/frame_encoder.hpp"
#include "hal/mavlink/message_table.hpp"
#include "hal/mavlink/parser.hpp"
#include "hal/mavlink/signing.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

namespace mav = loom::hal::mavlink;

struct Stream {
  const std::uint8_t* bytes;
  std::size_t size;
  const mav::ParserConfig* config;
  std::uint64_t frames = 0;
  std::uint64_t frames_v1 = 0;
  std::uint64_t frame_bytes = 0;
  std::uint64_t next_free_offset = 0;  // the end of the last frame
};

void check_frame(const mav::Frame& f, Stream* s) {
  const bool v2 = f.version == 2;
  LOOM_FUZZ_CHECK(f.version == 1 || f.version == 2, "version 1 or 2");
  LOOM_FUZZ_CHECK(v2 || s->config->accept_v1, "no v1 frame when v1 is refused");
  LOOM_FUZZ_CHECK(f.stream_offset >= s->next_free_offset, "frames do not overlap and come in order");
  LOOM_FUZZ_CHECK(f.stream_offset + f.wire_size <= s->size, "a frame lies inside the stream");
  const std::size_t header = v2 ? loom::cap::kMavlinkV2HeaderBytes : loom::cap::kMavlinkV1HeaderBytes;
  const std::size_t signature = f.is_signed ? loom::cap::kMavlinkSignatureBytes : 0;
  LOOM_FUZZ_CHECK(f.wire_size == header + f.payload_size + loom::cap::kMavlinkChecksumBytes + signature,
                  "wire_size is header + payload + checksum + signature");
  const std::uint8_t* w = s->bytes + f.stream_offset;
  LOOM_FUZZ_CHECK(w[0] == (v2 ? mav::kMagicV2 : mav::kMagicV1), "a frame starts at its magic");
  LOOM_FUZZ_CHECK(w[1] == f.payload_size, "payload length as on the wire");
  if (v2) {
    LOOM_FUZZ_CHECK(w[2] == f.incompat_flags && w[3] == f.compat_flags && w[4] == f.seq && w[5] == f.sysid &&
                        w[6] == f.compid,
                    "v2 header fields as on the wire");
    LOOM_FUZZ_CHECK((f.incompat_flags & ~mav::kIncompatSigned) == 0, "no unknown incompat flag");
    LOOM_FUZZ_CHECK(f.is_signed == ((f.incompat_flags & mav::kIncompatSigned) != 0), "signed iff flag 0x01");
    LOOM_FUZZ_CHECK(f.msgid == (std::uint32_t{w[7]} | (std::uint32_t{w[8]} << 8) | (std::uint32_t{w[9]} << 16)),
                    "v2 message id as on the wire");
  } else {
    LOOM_FUZZ_CHECK(w[2] == f.seq && w[3] == f.sysid && w[4] == f.compid && w[5] == f.msgid && !f.is_signed,
                    "v1 header fields as on the wire");
  }
  LOOM_FUZZ_CHECK(std::memcmp(f.payload, w + header, f.payload_size) == 0, "payload as on the wire");
  for (std::size_t i = f.payload_size; i < sizeof f.payload; ++i)
    LOOM_FUZZ_CHECK(f.payload[i] == 0, "payload zero-extended");
  const mav::MessageInfo* info = mav::find_message(f.msgid);
  LOOM_FUZZ_CHECK(info != nullptr, "only known messages");
  if (!v2) LOOM_FUZZ_CHECK(f.payload_size >= info->base_length && f.payload_size <= info->length, "v1 length");
  const std::size_t crc_at = header + f.payload_size;
  const std::uint16_t crc =
      mav::crc_accumulate(info->crc_extra, mav::crc_accumulate(w + 1, crc_at - 1, mav::kCrcInitial));
  LOOM_FUZZ_CHECK(crc == (std::uint16_t{w[crc_at]} | (std::uint16_t{w[crc_at + 1]} << 8)), "the checksum holds");
  if (s->config->key != nullptr) {
    if (f.is_signed) {
      std::uint8_t hash[mav::kSignatureHashBytes];
      mav::signature_hash(*s->config->key, w, f.wire_size - mav::kSignatureHashBytes, hash);
      LOOM_FUZZ_CHECK(std::memcmp(hash, w + f.wire_size - mav::kSignatureHashBytes, sizeof hash) == 0,
                      "with a key, the signature holds");
      LOOM_FUZZ_CHECK(f.signature_checked, "with a key, a signed frame is checked");
    }
    if (s->config->require_signed) LOOM_FUZZ_CHECK(f.is_signed, "signed frames required");
  } else {
    LOOM_FUZZ_CHECK(!f.signature_checked, "no key, nothing checked");
  }
  ++s->frames;
  if (!v2) ++s->frames_v1;
  s->frame_bytes += f.wire_size;
  s->next_free_offset = f.stream_offset + f.wire_size;
}

// Bit 4: from the last magic byte to the first, each candidate whose
// message id is known and whose bytes are all there gets its right
// checksum (and, with a key and the signed flag, its right signature).
// Back to front, so that a frame holding a later one in its payload is
// checksummed over the later one's final bytes.
void make_checksums_right(std::uint8_t* b, std::size_t size, const mav::ParserConfig& config) {
  for (std::size_t i = size; i-- > 0;) {
    const bool v2 = b[i] == mav::kMagicV2;
    if (!v2 && b[i] != mav::kMagicV1) continue;
    const std::size_t header = v2 ? loom::cap::kMavlinkV2HeaderBytes : loom::cap::kMavlinkV1HeaderBytes;
    if (i + header > size) continue;
    const std::uint32_t msgid =
        v2 ? std::uint32_t{b[i + 7]} | (std::uint32_t{b[i + 8]} << 8) | (std::uint32_t{b[i + 9]} << 16) : b[i + 5];
    const mav::MessageInfo* info = mav::find_message(msgid);
    if (info == nullptr) continue;
    const std::size_t crc_at = header + b[i + 1];
    if (i + crc_at + loom::cap::kMavlinkChecksumBytes > size) continue;
    const std::uint16_t crc = mav::crc_accumulate(info->crc_extra, mav::crc_accumulate(b + i + 1, crc_at - 1, mav::kCrcInitial));
    b[i + crc_at] = static_cast<std::uint8_t>(crc & 0xFF);
    b[i + crc_at + 1] = static_cast<std::uint8_t>(crc >> 8);
    const std::size_t total = crc_at + loom::cap::kMavlinkChecksumBytes + loom::cap::kMavlinkSignatureBytes;
    if (v2 && config.key != nullptr && (b[i + 2] & mav::kIncompatSigned) != 0 && i + total <= size)
      mav::signature_hash(*config.key, b + i, total - mav::kSignatureHashBytes, b + i + total - mav::kSignatureHashBytes);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  // The reference's signed golden frame is signed with this passphrase's key.
  static const mav::SigningKey key = mav::signing_key_from_passphrase("loom-test-passphrase");
  const std::uint8_t options = data[0];
  mav::ParserConfig config;
  config.accept_v1 = (options & 1) == 0;
  config.key = (options & 2) != 0 ? &key : nullptr;
  config.require_signed = (options & 4) != 0;
  const std::size_t datagram_bytes = (options & 8) != 0 ? std::size_t{data[1]} + 1 : size;

  std::vector<std::uint8_t> bytes(data + 2, data + size);
  if ((options & 16) != 0) make_checksums_right(bytes.data(), bytes.size(), config);
  Stream stream{bytes.data(), bytes.size(), &config};
  mav::Parser parser(config);
  mav::Frame frame;
  for (std::size_t at = 0; at < stream.size; at += datagram_bytes) {
    const std::size_t n = stream.size - at < datagram_bytes ? stream.size - at : datagram_bytes;
    parser.feed(stream.bytes + at, n, &frame, [&](const mav::Frame& f) { check_frame(f, &stream); });
    while (parser.flush(&frame)) check_frame(frame, &stream);
  }
  if (stream.size == 0) while (parser.flush(&frame)) check_frame(frame, &stream);
  const mav::ParserCounters& c = parser.counters();
  LOOM_FUZZ_CHECK(parser.buffered() == 0, "nothing held after flush()");
  LOOM_FUZZ_CHECK(c.frames == stream.frames && c.frames_v1 == stream.frames_v1, "the counters count the frames");
  LOOM_FUZZ_CHECK(c.bytes_discarded + stream.frame_bytes == stream.size,
                  "every byte is in a frame or counted as discarded");
  LOOM_FUZZ_CHECK(c.buffer_overflow == 0, "feed() drains every frame");
  return 0;
}
