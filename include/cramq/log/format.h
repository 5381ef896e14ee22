// Every layout constant of the cramq episode log (.cramlog). The byte-level specification is
// docs/log-format.md; this header and that document must agree, and both the writer and the reader
// take their numbers from here. All multi-byte fixed-width fields are little-endian.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace cramq::log::format {

// --- versions (docs/log-format.md, "Versioning") ---
// A reader refuses a file with a newer major version; a newer minor version only adds record types
// (which older readers skip) or fields appended to a record body (which older readers ignore).
inline constexpr std::uint16_t kMajorVersion = 1;
inline constexpr std::uint16_t kMinorVersion = 0;

// --- file header (docs/log-format.md, "File header") ---
//   offset size field
//        0    8 magic "\x89CRAMQL\n"
//        8    2 format major version
//       10    2 format minor version
//       12    4 flags (0; readers ignore bits they do not know)
//       16   16 episode UUID (RFC 4122 byte order)
//       32    8 wall-clock start, int64 ns since the Unix epoch
//       40    4 metadata length M (bytes of UTF-8 JSON)
//       44    M metadata JSON object
//     44+M    4 CRC32C of bytes [0, 44+M)
inline constexpr std::array<std::uint8_t, 8> kFileMagic = {0x89, 'C', 'R', 'A', 'M', 'Q', 'L', '\n'};
inline constexpr std::size_t kHeaderMagicOffset = 0;
inline constexpr std::size_t kHeaderMajorOffset = 8;
inline constexpr std::size_t kHeaderMinorOffset = 10;
inline constexpr std::size_t kHeaderFlagsOffset = 12;
inline constexpr std::size_t kHeaderUuidOffset = 16;
inline constexpr std::size_t kHeaderWallClockOffset = 32;
inline constexpr std::size_t kHeaderMetadataLengthOffset = 40;
inline constexpr std::size_t kHeaderFixedSize = 44;
inline constexpr std::size_t kHeaderCrcSize = 4;
inline constexpr std::uint32_t kMaxMetadataBytes = 1u << 20;
static_assert(kHeaderMetadataLengthOffset + 4 == kHeaderFixedSize);
static_assert(kHeaderUuidOffset + 16 == kHeaderWallClockOffset);

// --- chunks (docs/log-format.md, "Chunks") ---
//   offset size field
//        0    8 sync marker kChunkSync
//        8    1 chunk type (ChunkType)
//        9    1 compression (0 none, 1 zstd)
//       10    2 flags (0)
//       12    4 stored payload length P (bytes following the header)
//       16    4 uncompressed payload length U
//       20    4 record count
//       24    8 chunk sequence number (0, 1, 2, ... in file order)
//       32    8 smallest event time in the chunk (int64 ns; 0 when it has no events)
//       40    8 largest event time in the chunk
//       48    4 CRC32C of the stored payload (P bytes)
//       52    4 CRC32C of header bytes [0, 52)
//       56    P payload
inline constexpr std::array<std::uint8_t, 8> kChunkSync = {0xC7, 'C', 'Q', 'C', 'H', 'N', 'K', 0x1A};
inline constexpr std::size_t kChunkTypeOffset = 8;
inline constexpr std::size_t kChunkCompressionOffset = 9;
inline constexpr std::size_t kChunkFlagsOffset = 10;
inline constexpr std::size_t kChunkStoredLengthOffset = 12;
inline constexpr std::size_t kChunkUncompressedLengthOffset = 16;
inline constexpr std::size_t kChunkRecordCountOffset = 20;
inline constexpr std::size_t kChunkSequenceOffset = 24;
inline constexpr std::size_t kChunkTimeMinOffset = 32;
inline constexpr std::size_t kChunkTimeMaxOffset = 40;
inline constexpr std::size_t kChunkPayloadCrcOffset = 48;
inline constexpr std::size_t kChunkHeaderCrcOffset = 52;
inline constexpr std::size_t kChunkHeaderSize = 56;
static_assert(kChunkHeaderCrcOffset + 4 == kChunkHeaderSize);
static_assert(kChunkSync.size() == kChunkTypeOffset);

enum class ChunkType : std::uint8_t { kRecords = 1, kSummary = 2 };
enum class ChunkCompression : std::uint8_t { kNone = 0, kZstd = 1 };

// The writer never produces a payload (stored or uncompressed) larger than this; a reader rejects
// larger lengths without reading them, which bounds its memory whatever the file says.
inline constexpr std::uint32_t kMaxChunkPayload = 64u << 20;
inline constexpr std::size_t kMinChunkBytes = 4u << 10;

// --- trailer (docs/log-format.md, "Summary and trailer") ---
//   0 8 file offset of the summary chunk (uint64)
//   8 8 magic "CRAMQEND"
inline constexpr std::array<std::uint8_t, 8> kTrailerMagic = {'C', 'R', 'A', 'M', 'Q', 'E', 'N', 'D'};
inline constexpr std::size_t kTrailerSize = 16;

// --- records (docs/log-format.md, "Records") ---
// Each record in a chunk payload: varint type, varint body length L, L body bytes. Event bodies start
// with the zigzag varint delta of the event time from the previous event of the same chunk (the first
// event's delta is from 0).
// The value of each type is part of the format: never renumber, never reuse. 0 is reserved.
enum class RecordType : std::uint8_t {
  kReserved = 0,
  kSymbolDef = 1,
  kTermDef = 2,
  kTaskBegin = 3,
  kTaskStatus = 4,
  kTaskEnd = 5,
  kFailure = 6,
  kFluentChange = 7,
  kDesignatorCreate = 8,
  kDesignatorProperty = 9,
  kDesignatorEquate = 10,
  kDesignatorResolve = 11,
  kOccasionBegin = 12,
  kOccasionEnd = 13,
  kEvent = 14,
  kPoseSample = 15,
  kAnnotation = 16,
};
inline constexpr std::uint8_t kFirstEventType = 3;
inline constexpr std::uint8_t kLastKnownType = 16;
// The record type of Record alternative i (records.h) is i + 1.
inline constexpr std::uint8_t kRecordTypeOfVariantIndexOffset = 1;

inline constexpr std::size_t kMaxVarintBytes = 10;
// Limits a writer keeps and a reader enforces (a record breaking one is dropped as damaged).
inline constexpr std::uint32_t kMaxRecordBody = 1u << 20;
inline constexpr std::size_t kMaxAnnotationBytes = 64u << 10;
inline constexpr std::size_t kMaxSymbolBytes = 64u << 10;
inline constexpr std::size_t kMaxListItems = 4096;  // failure attributes, designator properties, arity
inline constexpr std::uint32_t kMaxTermDepth = 256;
inline constexpr std::uint64_t kMaxTermNodes = 1u << 16;
static_assert(kMaxAnnotationBytes + 64 < kMaxRecordBody);
static_assert(kMaxListItems * 2 * kMaxVarintBytes + 64 < kMaxRecordBody);

// Pose samples (type 15): frame symbol varint, then 7 zigzag varints, one per component in the order
// x y z qw qx qy qz: the residual of the component's IEEE-754 bit pattern (as int64) against a
// prediction from the same frame's previous samples in the same chunk: 0 before the first sample,
// the previous value after one, linear extrapolation 2*prev - prev2 (integer arithmetic modulo 2^64)
// after two. Lossless, and a smooth trajectory gives residuals of a few units.
inline constexpr std::size_t kPoseComponents = 7;

// Term definitions (type 2): varint id, kind byte (TermKind), then by kind — see docs/log-format.md.
inline constexpr std::size_t kFloatBytes = 8;

}  // namespace cramq::log::format
