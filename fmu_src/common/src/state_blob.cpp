// FMU state save/restore as one serialized blob (used for fmi2GetFMUstate too, so a state in
// memory and a serialized one are the same bytes).
//
// Layout (native byte order; a blob is meant for the same binary on the same machine):
//   "HSUFMUST" | u32 format version | u32 GUID length | GUID bytes | u64 total size |
//   payload | u64 FNV-1a checksum of everything before it
#include <array>
#include <cmath>
#include <cstring>

#include "fmu/error.hpp"
#include "fmu/instance.hpp"

namespace fmu {
namespace {

constexpr char kBlobMagic[8] = {'H', 'S', 'U', 'F', 'M', 'U', 'S', 'T'};
constexpr std::uint32_t kBlobVersion = 1;

std::uint64_t fnv1a64(const std::byte* data, std::size_t size) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (std::size_t i = 0; i < size; ++i) {
        h ^= static_cast<std::uint64_t>(data[i]);
        h *= 0x100000001b3ULL;
    }
    return h;
}

class Writer {
  public:
    template <class T>
    void put(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const auto* p = reinterpret_cast<const std::byte*>(&v);
        bytes.insert(bytes.end(), p, p + sizeof(T));
    }
    void putBytes(const void* data, std::size_t n) {
        put<std::uint64_t>(n);
        const auto* p = static_cast<const std::byte*>(data);
        bytes.insert(bytes.end(), p, p + n);
    }
    std::vector<std::byte> bytes;
};

class Reader {
  public:
    Reader(const std::byte* data, std::size_t size) : p_(data), end_(data + size) {}
    template <class T>
    T get() {
        static_assert(std::is_trivially_copyable_v<T>);
        need(sizeof(T));
        T v;
        std::memcpy(&v, p_, sizeof(T));
        p_ += sizeof(T);
        return v;
    }
    std::span<const std::byte> getBytes() {
        const auto n = get<std::uint64_t>();
        need(n);
        std::span<const std::byte> s(p_, n);
        p_ += n;
        return s;
    }
    std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

  private:
    void need(std::uint64_t n) const {
        if (n > remaining())
            throw Error("FMU state: the serialized state is truncated");
    }
    const std::byte* p_;
    const std::byte* end_;
};

}  // namespace

void Instance::checkBlob(const std::byte* data, std::size_t size) const {
    if (!data)
        throw Error("FMU state: the serialized state is NULL");
    const std::size_t header = sizeof kBlobMagic + 4 + 4;
    if (size < header + 8 + 8)
        throw Error("FMU state: the serialized state is too short (" + std::to_string(size) +
                    " bytes)");
    if (std::memcmp(data, kBlobMagic, sizeof kBlobMagic) != 0) {
        throw Error("FMU state: not a state of this FMU type (bad magic)");
    }
    Reader r(data + sizeof kBlobMagic, size - sizeof kBlobMagic);
    const auto version = r.get<std::uint32_t>();
    if (version != kBlobVersion) {
        throw Error("FMU state: format version " + std::to_string(version) +
                    ", this binary reads " + std::to_string(kBlobVersion));
    }
    const auto guidLength = r.get<std::uint32_t>();
    if (guidLength > size)
        throw Error("FMU state: the serialized state is truncated");
    std::string guid(guidLength, '\0');
    for (auto& ch : guid)
        ch = static_cast<char>(r.get<std::uint8_t>());
    if (guid != guid_) {
        throw Error("FMU state: saved by an FMU with GUID " + guid + ", this one is " + guid_);
    }
    const auto total = r.get<std::uint64_t>();
    if (total != size) {
        throw Error("FMU state: size " + std::to_string(size) + " bytes, the state says " +
                    std::to_string(total) + " (truncated or padded)");
    }
    std::uint64_t stored;
    std::memcpy(&stored, data + size - 8, 8);
    if (stored != fnv1a64(data, size - 8))
        throw Error("FMU state: checksum mismatch (corrupted)");
}

std::vector<std::byte> Instance::saveState() {
    Writer w;
    for (const char ch : kBlobMagic)
        w.put(ch);
    w.put(kBlobVersion);
    w.put(static_cast<std::uint32_t>(guid_.size()));
    for (const char ch : guid_)
        w.put(ch);
    const std::size_t sizeAt = w.bytes.size();
    w.put<std::uint64_t>(0);  // total size, patched below

    w.put<std::uint32_t>(state_);
    w.put(time_);
    w.put(startTime_);
    w.put<std::uint8_t>(stopTimeDefined_);
    w.put(stopTime_);
    w.put<std::uint8_t>(toleranceDefined_);
    w.put(tolerance_);
    w.put(lastSuccessfulTime_);
    w.put<std::uint8_t>(needConfigure_);
    w.putBytes(x_.data(), x_.size() * sizeof(double));
    w.put<std::uint64_t>(values_.slots().size());
    for (const Values::Slot& s : values_.slots()) {
        w.put(s.real);
        w.put(s.realDerivative);
        w.put(s.realTime);
        w.put(s.integer);
        w.put<std::uint8_t>(s.boolean);
        w.putBytes(s.string.data(), s.string.size());
    }
    const std::vector<std::byte> extra = model_->saveExtra();
    w.putBytes(extra.data(), extra.size());

    const std::uint64_t total = w.bytes.size() + 8;
    std::memcpy(w.bytes.data() + sizeAt, &total, sizeof total);
    w.put(fnv1a64(w.bytes.data(), w.bytes.size()));
    // Saving restarts the solver here, so that continuing and restoring are bit-identical.
    needReinit_ = true;
    return std::move(w.bytes);
}

void Instance::restoreState(const std::byte* data, std::size_t size) {
    checkBlob(data, size);
    Reader r(data, size - 8);
    r.get<std::array<char, 8>>();
    r.get<std::uint32_t>();
    const auto guidLength = r.get<std::uint32_t>();
    for (std::uint32_t i = 0; i < guidLength; ++i)
        r.get<char>();
    r.get<std::uint64_t>();

    const auto state = r.get<std::uint32_t>();
    const auto time = r.get<double>();
    const auto startTime = r.get<double>();
    const bool stopDefined = r.get<std::uint8_t>() != 0;
    const auto stopTime = r.get<double>();
    const bool tolDefined = r.get<std::uint8_t>() != 0;
    const auto tolerance = r.get<double>();
    const auto lastSuccessful = r.get<double>();
    const bool needConfigure = r.get<std::uint8_t>() != 0;
    const auto xBytes = r.getBytes();
    if (xBytes.size() != x_.size() * sizeof(double)) {
        throw Error("FMU state: " + std::to_string(xBytes.size() / sizeof(double)) +
                    " continuous states, this model has " + std::to_string(x_.size()));
    }
    const auto nSlots = r.get<std::uint64_t>();
    if (nSlots != values_.slots().size())
        throw Error("FMU state: wrong number of variables");
    std::vector<Values::Slot> slots(nSlots);
    for (Values::Slot& s : slots) {
        s.real = r.get<double>();
        s.realDerivative = r.get<double>();
        s.realTime = r.get<double>();
        s.integer = r.get<std::int32_t>();
        s.boolean = r.get<std::uint8_t>() != 0;
        const auto str = r.getBytes();
        s.string.assign(reinterpret_cast<const char*>(str.data()), str.size());
    }
    const auto extra = r.getBytes();
    if (r.remaining() != 0)
        throw Error("FMU state: unexpected trailing data");
    const unsigned allowed = kInstantiated | kInitializationMode | kStepComplete | kStepFailed |
                             kStepCanceled | kTerminated | kError;
    if ((state & allowed) == 0 || (state & (state - 1)) != 0) {
        throw Error("FMU state: invalid saved FMI state " + std::to_string(state));
    }

    // all checked: apply
    state_ = state == kStepFailed || state == kStepCanceled ? kStepComplete : state;
    time_ = time;
    startTime_ = startTime;
    stopTimeDefined_ = stopDefined;
    stopTime_ = stopTime;
    toleranceDefined_ = tolDefined;
    tolerance_ = tolerance;
    environment_.tolerance = tolerance;
    lastSuccessfulTime_ = lastSuccessful;
    std::memcpy(x_.data(), xBytes.data(), xBytes.size());
    values_.slots() = std::move(slots);
    values_.setEvaluationTime(time_);
    if (state_ == kStepComplete || state_ == kTerminated || state_ == kError) {
        model_->configure(values_);
        needConfigure_ = false;
    } else {
        needConfigure_ = true;  // configured again on the next use
        static_cast<void>(needConfigure);
    }
    model_->restoreExtra(extra);
    outputsValid_ = state_ != kInitializationMode;  // the saved outputs belong to the saved state
    needReinit_ = true;
    lastStepSize_ = 0.0;  // no input history across a restore
}

}  // namespace fmu
