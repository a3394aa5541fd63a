/*
 * make_jpeg_seed.c - writes fuzz/corpus-ptm/jpeg_lrgb_8x8.ptm, a valid PTM_FORMAT_JPEG_LRGB
 * seed (nine greyscale JFIF planes, plane 1 relative to plane 0, side info
 * on plane 2), so the fuzzer starts inside the JPEG path.
 *   cc fuzz/make_jpeg_seed.c -ljpeg -o /tmp/s && /tmp/s > fuzz/corpus-ptm/jpeg_lrgb_8x8.ptm
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <jpeglib.h>
static size_t jp(const unsigned char *img, int w, int h, unsigned char **out){
 struct jpeg_compress_struct c; struct jpeg_error_mgr e; unsigned long size=0; *out=NULL;
 c.err=jpeg_std_error(&e); jpeg_create_compress(&c); jpeg_mem_dest(&c,out,&size);
 c.image_width=w; c.image_height=h; c.input_components=1; c.in_color_space=JCS_GRAYSCALE;
 jpeg_set_defaults(&c); jpeg_set_quality(&c,75,TRUE); jpeg_start_compress(&c,TRUE);
 for(int y=0;y<h;y++){ JSAMPROW r=(JSAMPROW)(img+y*w); jpeg_write_scanlines(&c,&r,1);} jpeg_finish_compress(&c); jpeg_destroy_compress(&c); return size;}
int main(void){ enum{W=8,H=8}; unsigned char pl[9][W*H], *j[9]; size_t sz[9];
 for(int k=0;k<9;k++) for(int i=0;i<W*H;i++) pl[k][i]=(unsigned char)(100+10*k+i);
 for(int k=0;k<9;k++) sz[k]=jp(pl[k],W,H,&j[k]);
 printf("PTM_1.2\nPTM_FORMAT_JPEG_LRGB\n%d\n%d\n1 1 1 1 1 1\n0 0 0 0 0 0\n75\n0 0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 0 0\n0 1 2 3 4 5 6 7 8\n-1 0 -1 -1 -1 -1 -1 -1 -1\n",W,H);
 for(int k=0;k<9;k++) printf("%zu ",sz[k]); printf("\n0 0 5 0 0 0 0 0 0\n");
 for(int k=0;k<9;k++){ fwrite(j[k],1,sz[k],stdout); if(k==2) fwrite("\0\0\0\5\7",1,5,stdout);} return 0;}
