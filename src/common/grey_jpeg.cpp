#include "ugvwatch/common/grey_jpeg.hpp"

#include <jerror.h>
#include <jpeglib.h>

#include <csetjmp>
#include <cstdio>  // jpeglib.h needs FILE
#include <cstdlib>
#include <string>

namespace ugvwatch {

namespace {

// libjpeg reports a fatal error by calling error_exit, which must not return: it jumps back to
// the call that started the work. The functions below that call setjmp hold nothing with a
// destructor, so the jump skips none.
struct JpegErrors {
  jpeg_error_mgr manager;  // first, so that libjpeg's pointer to it is one to the whole
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
  bool warned;
};

[[noreturn]] void on_error(j_common_ptr info) {
  auto* errors = reinterpret_cast<JpegErrors*>(info->err);
  (*info->err->format_message)(info, errors->message);
  std::longjmp(errors->jump, 1);
}

// Warnings are kept (the first one), never printed: libjpeg's default writes them to stderr. A
// few bytes of padding between markers, which some cameras send, is no fault of the picture.
void on_message(j_common_ptr info, int level) {
  if (level >= 0) return;  // trace messages
  auto* errors = reinterpret_cast<JpegErrors*>(info->err);
  if (info->err->msg_code == JWRN_EXTRANEOUS_DATA || errors->warned) return;
  (*info->err->format_message)(info, errors->message);
  errors->warned = true;
}

void prepare(JpegErrors& errors) {
  jpeg_std_error(&errors.manager);
  errors.manager.error_exit = on_error;
  errors.manager.emit_message = on_message;
  errors.message[0] = '\0';
  errors.warned = false;
}

enum class Decoded { ok, failed, other_size };

Decoded decode_into(const std::uint8_t* data, std::size_t size, ImageSize expected, std::uint8_t* out,
                    std::size_t stride, JpegErrors& errors, ImageSize* found) {
  jpeg_decompress_struct info;
  info.err = &errors.manager;
  if (setjmp(errors.jump)) {
    jpeg_destroy_decompress(&info);
    return Decoded::failed;
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, data, static_cast<unsigned long>(size));
  jpeg_read_header(&info, TRUE);
  *found = {static_cast<int>(info.image_width), static_cast<int>(info.image_height)};
  if (*found != expected) {
    jpeg_destroy_decompress(&info);
    return Decoded::other_size;
  }
  info.out_color_space = JCS_GRAYSCALE;
  jpeg_start_decompress(&info);
  while (info.output_scanline < info.output_height) {
    JSAMPROW row = out + static_cast<std::size_t>(info.output_scanline) * stride;
    jpeg_read_scanlines(&info, &row, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return Decoded::ok;
}

bool encode_into(const std::uint8_t* pixels, ImageSize size, std::size_t stride, int quality,
                 JpegErrors& errors, unsigned char** buffer, unsigned long* length) {
  jpeg_compress_struct info;
  info.err = &errors.manager;
  if (setjmp(errors.jump)) {
    jpeg_destroy_compress(&info);
    return false;
  }
  jpeg_create_compress(&info);
  jpeg_mem_dest(&info, buffer, length);
  info.image_width = static_cast<JDIMENSION>(size.width);
  info.image_height = static_cast<JDIMENSION>(size.height);
  info.input_components = 1;
  info.in_color_space = JCS_GRAYSCALE;
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, quality, TRUE);
  jpeg_start_compress(&info, TRUE);
  while (info.next_scanline < info.image_height) {
    // libjpeg's row type is not const, but compression only reads the rows.
    JSAMPROW row = const_cast<std::uint8_t*>(pixels + static_cast<std::size_t>(info.next_scanline) * stride);
    jpeg_write_scanlines(&info, &row, 1);
  }
  jpeg_finish_compress(&info);
  jpeg_destroy_compress(&info);
  return true;
}

std::string size_text(ImageSize s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

}  // namespace

Status decode_grey_jpeg(std::span<const std::uint8_t> jpeg, ImageSize expected, std::uint8_t* out,
                        std::size_t stride) {
  if (jpeg.empty()) return error_message("no JPEG data");
  if (expected.width <= 0 || expected.height <= 0 || stride < static_cast<std::size_t>(expected.width))
    return error_message("a " + size_text(expected) + " target with rows " + std::to_string(stride) +
                         " bytes apart cannot hold a grey picture");
  JpegErrors errors;
  prepare(errors);
  ImageSize found;
  switch (decode_into(jpeg.data(), jpeg.size(), expected, out, stride, errors, &found)) {
    case Decoded::failed:
      return error_message(errors.message);
    case Decoded::other_size:
      return error_message("the JPEG is " + size_text(found) + ", not the expected " + size_text(expected));
    case Decoded::ok:
      break;
  }
  if (errors.warned) return error_message(errors.message);
  return {};
}

Result<std::vector<std::uint8_t>> encode_grey_jpeg(const std::uint8_t* pixels, ImageSize size,
                                                   std::size_t stride, int quality) {
  if (pixels == nullptr || size.width <= 0 || size.height <= 0 ||
      stride < static_cast<std::size_t>(size.width))
    return error_message("no grey picture of " + size_text(size) + " with rows " + std::to_string(stride) +
                         " bytes apart to encode");
  if (quality < 1 || quality > 100)
    return error_message("JPEG quality " + std::to_string(quality) + " is not 1-100");
  JpegErrors errors;
  prepare(errors);
  unsigned char* buffer = nullptr;
  unsigned long length = 0;
  const bool encoded = encode_into(pixels, size, stride, quality, errors, &buffer, &length);
  std::vector<std::uint8_t> out;
  if (encoded) out.assign(buffer, buffer + length);
  std::free(buffer);  // libjpeg's memory destination allocates with malloc
  if (!encoded) return error_message(errors.message);
  return out;
}

}  // namespace ugvwatch
