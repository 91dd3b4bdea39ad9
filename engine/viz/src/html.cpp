#include "html.hpp"

namespace catchsim::html {

std::string page_start(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + xml_escape(title) +
         "</title>\n"
         "<style>body{font-family:'DejaVu Sans',sans-serif;margin:24px;color:#222;max-width:1400px}"
        "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #bbb;padding:4px 10px;text-align:right}"
        "th{background:#eef}td:first-child,th:first-child{text-align:left}figure{display:inline-block;margin:6px;"
        "vertical-align:top}figure>svg{display:block;max-width:100%;height:auto}"
        "figcaption{font-size:12px;color:#555;max-width:900px}img{border:1px solid #ddd}</style></head><body>\n";
}

std::string page_end() {
  return "<script>window.addEventListener('load',function(){var im=document.images,ok=0,n=im.length;"
         "for(var i=0;i<im.length;i++)if(im[i].complete&&im[i].naturalWidth>0)ok++;"
         "var sv=document.querySelectorAll('figure > svg'),boxes=[];n+=sv.length;"
         "for(var j=0;j<sv.length;j++){var r=sv[j].getBoundingClientRect();if(r.width>0&&r.height>0)ok++;"
         "boxes.push([r.left+scrollX,r.top+scrollY,r.width,r.height].map(Math.round).join(','));}"
         "document.body.setAttribute('data-figures',boxes.join(';'));"
         "document.body.setAttribute('data-height',Math.ceil(document.documentElement.scrollHeight));"
         "document.title='catchsim report: '+ok+' of '+n+' images loaded';});</script>\n</body></html>\n";
}

}  // namespace catchsim::html
