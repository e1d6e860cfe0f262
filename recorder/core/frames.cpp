#include "recorder/core/frames.h"

#include <stdexcept>
#include <type_traits>

#include "common/core/overloaded.h"

namespace usar::recorder {
namespace {

constexpr char kHello = 'H';
constexpr char kChannel = 'C';
constexpr char kSample = 'M';
constexpr char kInstance = 'I';
constexpr char kGo = 'G';
/// Bigger than any sample of the system (a full map snapshot is a few MB).
constexpr std::uint32_t kMaxFrame = 256u * 1024u * 1024u;

template <class T>
void put(std::string& out, T v) {
  static_assert(std::is_unsigned_v<T>);
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_str16(std::string& out, const std::string& s) {
  if (s.size() > 0xffff) throw std::invalid_argument("frame string longer than 65535 bytes: " + s.substr(0, 64));
  put<std::uint16_t>(out, static_cast<std::uint16_t>(s.size()));
  out += s;
}

class Cursor {
 public:
  Cursor(std::string_view body, char kind) : body_(body), kind_(kind) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      v |= static_cast<T>(static_cast<T>(static_cast<unsigned char>(body_[pos_ + i])) << (8 * i));
    pos_ += sizeof(T);
    return v;
  }
  std::string str16() {
    const auto n = get<std::uint16_t>();
    need(n);
    std::string s(body_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  std::string rest() {
    std::string s(body_.substr(pos_));
    pos_ = body_.size();
    return s;
  }

 private:
  void need(std::size_t n) const {
    if (body_.size() - pos_ < n)
      throw std::runtime_error(std::string("recorder pipe: frame '") + kind_ + "' is " + std::to_string(body_.size()) +
                               " bytes, too short for its fields");
  }
  std::string_view body_;
  char kind_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string encode(const Frame& f) {
  std::string body;
  std::visit(Overloaded{
                 [&](const Hello& h) {
                   body.push_back(kHello);
                   body += h.json;
                 },
                 [&](const ChannelDef& c) {
                   body.push_back(kChannel);
                   put<std::uint32_t>(body, c.id);
                   put_str16(body, c.topic);
                   put_str16(body, c.type);
                   put_str16(body, c.writer);
                 },
                 [&](const Sample& s) {
                   body.reserve(29 + s.cdr.size());
                   body.push_back(kSample);
                   put<std::uint32_t>(body, s.channel);
                   put<std::uint64_t>(body, s.sequence);
                   put<std::uint64_t>(body, s.log_ns);
                   put<std::uint64_t>(body, s.publish_ns);
                   body += s.cdr;
                 },
                 [&](const InstanceChange& i) {
                   body.push_back(kInstance);
                   put<std::uint32_t>(body, i.channel);
                   put<std::uint64_t>(body, i.sequence);
                 },
                 [&](const Go&) { body.push_back(kGo); },
             },
             f);
  if (body.size() > kMaxFrame) throw std::invalid_argument("frame of " + std::to_string(body.size()) + " bytes");
  std::string out;
  out.reserve(4 + body.size());
  put<std::uint32_t>(out, static_cast<std::uint32_t>(body.size()));
  out += body;
  return out;
}

void FrameDecoder::feed(std::string_view bytes) {
  if (pos_ > 0 && pos_ == buffer_.size()) {
    buffer_.clear();
    pos_ = 0;
  } else if (pos_ > (1u << 20)) {
    buffer_.erase(0, pos_);
    pos_ = 0;
  }
  buffer_.append(bytes);
}

std::optional<Frame> FrameDecoder::next() {
  if (pending() < 4) return std::nullopt;
  std::uint32_t len = 0;
  for (int i = 0; i < 4; ++i) len |= static_cast<std::uint32_t>(static_cast<unsigned char>(buffer_[pos_ + i])) << (8 * i);
  if (len == 0 || len > kMaxFrame)
    throw std::runtime_error("recorder pipe: frame length " + std::to_string(len) + " (allowed 1.." +
                             std::to_string(kMaxFrame) + ")");
  if (pending() < 4 + static_cast<std::size_t>(len)) return std::nullopt;
  const std::string_view all(buffer_);
  const char kind = all[pos_ + 4];
  Cursor c(all.substr(pos_ + 5, len - 1), kind);
  pos_ += 4 + len;
  switch (kind) {
    case kHello:
      return Hello{c.rest()};
    case kChannel: {
      ChannelDef d;
      d.id = c.get<std::uint32_t>();
      d.topic = c.str16();
      d.type = c.str16();
      d.writer = c.str16();
      return d;
    }
    case kSample: {
      Sample s;
      s.channel = c.get<std::uint32_t>();
      s.sequence = c.get<std::uint64_t>();
      s.log_ns = c.get<std::uint64_t>();
      s.publish_ns = c.get<std::uint64_t>();
      s.cdr = c.rest();
      return s;
    }
    case kInstance: {
      InstanceChange i;
      i.channel = c.get<std::uint32_t>();
      i.sequence = c.get<std::uint64_t>();
      return i;
    }
    case kGo:
      return Go{};
    default:
      throw std::runtime_error(std::string("recorder pipe: unknown frame kind '") + kind +
                               "' (allowed: H, C, M, I, G)");
  }
}

}  // namespace usar::recorder
