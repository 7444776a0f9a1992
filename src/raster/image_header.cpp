// Image sizes from headers, so that a decompression bomb is refused before OpenCV allocates it.
#include "image_header.h"

#include <algorithm>
#include <initializer_list>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <string>

namespace otvec {
namespace {

using Bytes = std::vector<uint8_t>;

uint64_t be16(const Bytes& b, size_t i) { return (uint64_t(b[i]) << 8) | b[i + 1]; }
uint64_t le16(const Bytes& b, size_t i) { return uint64_t(b[i]) | (uint64_t(b[i + 1]) << 8); }
uint64_t be32(const Bytes& b, size_t i) { return (be16(b, i) << 16) | be16(b, i + 2); }
uint64_t le32(const Bytes& b, size_t i) { return le16(b, i) | (le16(b, i + 2) << 16); }
int64_t sle32(const Bytes& b, size_t i) { return static_cast<int32_t>(static_cast<uint32_t>(le32(b, i))); }
bool starts(const Bytes& b, const char* magic, size_t at = 0) {
  const size_t n = std::strlen(magic);
  return b.size() >= at + n && std::memcmp(b.data() + at, magic, n) == 0;
}

bool png(const Bytes& b, uint64_t& w, uint64_t& h) {
  if (b.size() < 24 || !starts(b, "\x89PNG")) return false;
  w = be32(b, 16);
  h = be32(b, 20);
  return true;
}

bool bmp(const Bytes& b, uint64_t& w, uint64_t& h) {
  if (b.size() < 26 || !starts(b, "BM")) return false;
  w = le32(b, 18);
  h = static_cast<uint64_t>(std::abs(sle32(b, 22)));
  return true;
}

bool jpeg(const Bytes& b, uint64_t& w, uint64_t& h) {
  if (b.size() < 4 || b[0] != 0xFF || b[1] != 0xD8) return false;
  for (size_t i = 2; i + 9 < b.size();) {
    if (b[i] != 0xFF) { ++i; continue; }
    const uint8_t marker = b[i + 1];
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
      h = be16(b, i + 5);
      w = be16(b, i + 7);
      return true;
    }
    if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) { i += 2; continue; }
    i += 2 + be16(b, i + 2);
  }
  return false;
}

// The first image of a TIFF (OpenCV reads that one), classic or BigTIFF, either byte order.
bool tiff(const Bytes& b, uint64_t& w, uint64_t& h) {
  if (b.size() < 8 || !(starts(b, "II") || starts(b, "MM"))) return false;
  const bool le = b[0] == 'I';
  auto u16 = [&](size_t i) { return le ? le16(b, i) : be16(b, i); };
  auto u32 = [&](size_t i) { return le ? le32(b, i) : be32(b, i); };
  auto u64 = [&](size_t i) { return le ? (u32(i) | (u32(i + 4) << 32)) : ((u32(i) << 32) | u32(i + 4)); };
  const uint64_t version = u16(2);
  if (version != 42 && version != 43) return false;
  const bool big = version == 43;
  if (big && b.size() < 16) return false;
  const uint64_t ifd = big ? u64(8) : u32(4);
  const size_t count_size = big ? 8 : 2, entry = big ? 20 : 12, value_at = big ? 12 : 8;
  if (ifd > b.size() || b.size() - ifd < count_size) return false;
  const uint64_t n = big ? u64(ifd) : u16(ifd);
  bool has_w = false, has_h = false;
  for (uint64_t k = 0; k < n; ++k) {
    const uint64_t at = ifd + count_size + k * entry;
    if (at + entry > b.size()) break;
    const uint64_t tag = u16(at), type = u16(at + 2);
    if (tag != 256 && tag != 257) continue;
    // SHORT, LONG (and LONG8 in a BigTIFF, whose entries have room for it), or their signed
    // kinds, whose negative values are no size: any other type leaves the size unread (0).
    const size_t v_at = at + value_at;
    uint64_t v = 0;
    if (type == 3) v = u16(v_at);
    else if (type == 4) v = u32(v_at);
    else if (type == 16 && big) v = u64(v_at);
    else if (type == 8) v = static_cast<int16_t>(u16(v_at)) > 0 ? u16(v_at) : 0;
    else if (type == 9) v = static_cast<int32_t>(u32(v_at)) > 0 ? u32(v_at) : 0;
    else if (type == 17 && big) v = static_cast<int64_t>(u64(v_at)) > 0 ? u64(v_at) : 0;
    (tag == 256 ? w : h) = v;
    (tag == 256 ? has_w : has_h) = true;
  }
  return has_w && has_h;
}

bool webp(const Bytes& b, uint64_t& w, uint64_t& h) {
  if (b.size() < 32 || !starts(b, "RIFF") || !starts(b, "WEBP", 8)) return false;
  if (starts(b, "VP8X", 12)) {
    w = 1 + (le32(b, 24) & 0xFFFFFF);
    h = 1 + (le32(b, 27) & 0xFFFFFF);
    return true;
  }
  if (starts(b, "VP8L", 12) && b[20] == 0x2F) {
    const uint64_t bits = le32(b, 21);
    w = 1 + (bits & 0x3FFF);
    h = 1 + ((bits >> 14) & 0x3FFF);
    return true;
  }
  if (starts(b, "VP8 ", 12) && b[23] == 0x9D && b[24] == 0x01 && b[25] == 0x2A) {
    w = le16(b, 26) & 0x3FFF;
    h = le16(b, 28) & 0x3FFF;
    return true;
  }
  return false;
}

// Whitespace-separated header fields of the PNM family, '#' comments skipped.
struct Tokens {
  const Bytes& b;
  size_t i;
  bool next(std::string& t) {
    t.clear();
    while (i < b.size()) {
      if (b[i] == '#') {
        while (i < b.size() && b[i] != '\n') ++i;
      } else if (std::isspace(b[i])) {
        ++i;
      } else {
        break;
      }
    }
    while (i < b.size() && !std::isspace(b[i]) && t.size() < 24) t += static_cast<char>(b[i++]);
    return !t.empty();
  }
  bool number(uint64_t& v) {
    std::string t;
    if (!next(t) || t.find_first_not_of("0123456789") != std::string::npos || t.size() > 19) return false;
    v = std::stoull(t);
    return true;
  }
};

// PBM/PGM/PPM (P1-P6), PFM (PF, Pf) and PAM (P7 with WIDTH and HEIGHT lines).
bool pnm(const Bytes& b, uint64_t& w, uint64_t& h) {
  if (b.size() < 3 || b[0] != 'P') return false;
  Tokens t{b, 2};
  if ((b[1] >= '1' && b[1] <= '6') || b[1] == 'F' || b[1] == 'f') return t.number(w) && t.number(h);
  if (b[1] != '7') return false;
  bool has_w = false, has_h = false;
  std::string key;
  while (!(has_w && has_h) && t.next(key) && key != "ENDHDR") {
    if (key == "WIDTH") has_w = t.number(w);
    else if (key == "HEIGHT") has_h = t.number(h);
  }
  return has_w && has_h;
}

bool sun_raster(const Bytes& b, uint64_t& w, uint64_t& h) {
  if (b.size() < 12 || be32(b, 0) != 0x59A66A95) return false;
  w = be32(b, 4);
  h = be32(b, 8);
  return true;
}

// Radiance: text lines up to a blank one, then the resolution line, e.g. "-Y 480 +X 640".
bool radiance(const Bytes& b, uint64_t& w, uint64_t& h) {
  if (!starts(b, "#?")) return false;
  size_t i = 0;
  while (i < b.size()) {
    const size_t end = std::min(b.size(), i + 4096);
    size_t j = i;
    while (j < end && b[j] != '\n') ++j;
    if (j == end) return false;
    if (j == i) {  // the blank line: the resolution follows
      Tokens t{b, j + 1};
      std::string a, c;
      uint64_t n1 = 0, n2 = 0;
      if (!t.next(a) || !t.number(n1) || !t.next(c) || !t.number(n2) || a.size() != 2 || c.size() != 2) return false;
      (a[1] == 'Y' ? h : w) = n1;
      (a[1] == 'Y' ? w : h) = n2;
      return true;
    }
    i = j + 1;
  }
  return false;
}

// OpenEXR: attributes (name, type, size, value) up to an empty name; the size is dataWindow's.
bool exr(const Bytes& b, uint64_t& w, uint64_t& h) {
  if (b.size() < 8 || le32(b, 0) != 20000630) return false;
  size_t i = 8;
  while (i < b.size() && b[i] != 0) {
    const size_t name_end = std::find(b.begin() + i, b.end(), uint8_t(0)) - b.begin();
    if (name_end >= b.size()) return false;
    const std::string name(b.begin() + i, b.begin() + name_end);
    const size_t type_end = std::find(b.begin() + name_end + 1, b.end(), uint8_t(0)) - b.begin();
    if (type_end + 4 >= b.size()) return false;
    const uint64_t size = le32(b, type_end + 1);
    const size_t value = type_end + 5;
    if (size > b.size() - value) return false;
    if (name == "dataWindow" && size == 16) {
      w = static_cast<uint64_t>(std::abs(sle32(b, value + 8) - sle32(b, value) + 1));
      h = static_cast<uint64_t>(std::abs(sle32(b, value + 12) - sle32(b, value + 4) + 1));
      return true;
    }
    i = value + size;
  }
  return false;
}

// JPEG 2000: a JP2 file's image header box, or a raw codestream's SIZ marker.
bool jpeg2000(const Bytes& b, uint64_t& w, uint64_t& h) {
  if (b.size() >= 24 && be16(b, 0) == 0xFF4F && be16(b, 2) == 0xFF51) {
    const uint64_t xs = be32(b, 8), ys = be32(b, 12), xo = be32(b, 16), yo = be32(b, 20);
    w = xs > xo ? xs - xo : 0;
    h = ys > yo ? ys - yo : 0;
    return true;
  }
  if (!starts(b, "jP  ", 4)) return false;
  for (size_t i = 0; i + 8 <= b.size();) {
    if (starts(b, "ihdr", i + 4) && i + 16 <= b.size()) {
      h = be32(b, i + 8);
      w = be32(b, i + 12);
      return true;
    }
    uint64_t len = be32(b, i);
    if (starts(b, "jp2h", i + 4)) len = 8;  // a superbox: step into it
    if (len < 8) return false;
    i += len;
  }
  return false;
}

} // namespace

bool has_image_signature(const Bytes& b) {
  auto starts = [&](std::initializer_list<int> magic) {
    if (b.size() < magic.size()) return false;
    size_t i = 0;
    for (int m : magic)
      if (m >= 0 && b[i++] != m) return false;
      else if (m < 0) ++i;
    return true;
  };
  const bool pnm = b.size() >= 3 && b[0] == 'P' && ((b[1] >= '1' && b[1] <= '7') || b[1] == 'F' || b[1] == 'f') &&
                   (b[2] == ' ' || b[2] == '\t' || b[2] == '\n' || b[2] == '\r');
  return pnm || starts({0x89, 'P', 'N', 'G'}) || starts({0xFF, 0xD8, 0xFF}) || starts({'B', 'M'}) ||
         starts({'I', 'I', 42, 0}) || starts({'M', 'M', 0, 42}) || starts({'R', 'I', 'F', 'F', -1, -1, -1, -1, 'W', 'E', 'B', 'P'}) ||
         starts({0x59, 0xA6, 0x6A, 0x95}) || starts({'#', '?', 'R', 'A', 'D', 'I', 'A', 'N', 'C', 'E'}) ||
         starts({'#', '?', 'R', 'G', 'B', 'E'}) || starts({0x76, 0x2F, 0x31, 0x01}) ||
         starts({0, 0, 0, 0x0C, 'j', 'P', ' ', ' '}) || starts({0xFF, 0x4F, 0xFF, 0x51});
}

bool image_header_size(const Bytes& b, uint64_t& w, uint64_t& h) {
  return png(b, w, h) || bmp(b, w, h) || jpeg(b, w, h) || tiff(b, w, h) || webp(b, w, h) || pnm(b, w, h) ||
         sun_raster(b, w, h) || radiance(b, w, h) || exr(b, w, h) || jpeg2000(b, w, h);
}

} // namespace otvec
