#pragma once
// A Beast Body that forwards each received chunk to a BodySink, so that large uploads are
// streamed (to a temporary file, hashed on the way) instead of buffered in memory.
#include <boost/beast/core/buffers_range.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/optional.hpp>
#include <boost/system/error_code.hpp>

#include "seampath/http/message.hpp"

namespace seampath::http::detail {

// The error a sink reports by returning false; the route's handler explains it.
inline boost::system::error_code sink_aborted() {
  return boost::system::errc::make_error_code(boost::system::errc::operation_canceled);
}

struct sink_body {
  using value_type = std::shared_ptr<BodySink>;

  class reader {
   public:
    template <bool isRequest, class Fields>
    reader(boost::beast::http::header<isRequest, Fields>&, value_type& sink) : sink_(sink) {}

    void init(const boost::optional<std::uint64_t>&, boost::system::error_code& ec) { ec = {}; }

    template <class ConstBufferSequence>
    std::size_t put(const ConstBufferSequence& buffers, boost::system::error_code& ec) {
      std::size_t n = 0;
      for (auto b : boost::beast::buffers_range_ref(buffers)) {
        if (!sink_->write({static_cast<const char*>(b.data()), b.size()})) {
          ec = sink_aborted();
          return n;
        }
        n += b.size();
      }
      ec = {};
      return n;
    }

    void finish(boost::system::error_code& ec) { ec = {}; }

   private:
    value_type& sink_;
  };
};

}  // namespace seampath::http::detail
