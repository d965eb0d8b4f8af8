#include "reports/files/zstd_frames.h"

#include <stdexcept>
#include <vector>

#include <zstd.h>

namespace perch {

std::string CompressFrame(std::string_view bytes) {
  ZSTD_CCtx* context = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(context, ZSTD_c_compressionLevel, 3);
  ZSTD_CCtx_setParameter(context, ZSTD_c_checksumFlag, 1);
  ZSTD_CCtx_setParameter(context, ZSTD_c_contentSizeFlag, 1);
  std::string frame(ZSTD_compressBound(bytes.size()), '\0');
  const std::size_t size = ZSTD_compress2(context, frame.data(), frame.size(), bytes.data(), bytes.size());
  ZSTD_freeCCtx(context);
  // Only a programmer error can fail here (the bound is enough): always-on check.
  if (ZSTD_isError(size)) throw std::logic_error(std::string("zstd: ") + ZSTD_getErrorName(size));
  frame.resize(size);
  return frame;
}

std::size_t FirstFrameSize(std::string_view bytes) {
  const std::size_t size = ZSTD_findFrameCompressedSize(bytes.data(), bytes.size());
  return ZSTD_isError(size) ? 0 : size;
}

Status DecompressFrames(std::string_view frames, std::string* out) {
  while (!frames.empty()) {
    const std::size_t size = FirstFrameSize(frames);
    const unsigned long long content = size == 0 ? ZSTD_CONTENTSIZE_ERROR : ZSTD_getFrameContentSize(frames.data(), size);
    if (content == ZSTD_CONTENTSIZE_ERROR || content == ZSTD_CONTENTSIZE_UNKNOWN) {
      return Status::BadInput("not a whole zstd frame (torn or damaged)");
    }
    const std::size_t start = out->size();
    out->resize(start + content);
    const std::size_t got = ZSTD_decompress(out->data() + start, content, frames.data(), size);
    if (ZSTD_isError(got) || got != content) {
      out->resize(start);
      return Status::BadInput(std::string("zstd frame does not decompress: ") +
                              (ZSTD_isError(got) ? ZSTD_getErrorName(got) : "short"));
    }
    frames.remove_prefix(size);
  }
  return Status::Ok();
}

CsvLineReader::~CsvLineReader() {
  if (file_ != nullptr) std::fclose(file_);
  if (stream_ != nullptr) ZSTD_freeDStream(static_cast<ZSTD_DStream*>(stream_));
}

bool CsvLineReader::Open(const std::string& path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) return false;
  if (path.ends_with(".zst")) stream_ = ZSTD_createDStream();
  return true;
}

bool CsvLineReader::Fill() {
  if (done_ || file_ == nullptr) return false;
  constexpr std::size_t kRead = 1 << 16;
  if (input_pos_ >= input_.size() && !pending_) {
    input_.resize(kRead);
    input_.resize(std::fread(input_.data(), 1, kRead, file_));
    input_pos_ = 0;
    if (input_.empty()) {
      done_ = true;
      return false;
    }
  }
  buffer_.erase(0, buffer_pos_);
  buffer_pos_ = 0;
  if (stream_ == nullptr) {
    buffer_.append(input_, input_pos_);
    input_pos_ = input_.size();
    return true;
  }
  std::vector<char> chunk(ZSTD_DStreamOutSize());
  ZSTD_inBuffer in{input_.data(), input_.size(), input_pos_};
  ZSTD_outBuffer out{chunk.data(), chunk.size(), 0};
  const std::size_t result = ZSTD_decompressStream(static_cast<ZSTD_DStream*>(stream_), &out, &in);
  input_pos_ = in.pos;
  pending_ = out.pos == out.size;  // the decoder may hold more output for the same input
  if (ZSTD_isError(result)) {
    done_ = true;
    return false;
  }
  buffer_.append(chunk.data(), out.pos);
  return true;
}

bool CsvLineReader::ReadLine(std::string* line) {
  for (;;) {
    const std::size_t newline = buffer_.find('\n', buffer_pos_);
    if (newline != std::string::npos) {
      line->assign(buffer_, buffer_pos_, newline - buffer_pos_);
      buffer_pos_ = newline + 1;
      return true;
    }
    if (!Fill()) return false;  // a last line without newline is torn: not returned
  }
}

}  // namespace perch
