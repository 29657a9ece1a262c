// A small canvas (c.width=128) drawn pixel by pixel, then read back and written with getImageData/putImageData.
// frames: 0,1,5
// expect: 0 0 0 0 0 0 255
// expect: 0 127 0 0 0 0 255
c.width=128;c.height=72
for(X=0;X<128;X++)for(Y=0;Y<72;Y++){x.fillStyle=R(X*2,Y*3,(X^Y)*4+t*60);x.fillRect(X,Y,1,1)}
d=x.getImageData(0,0,64,36);for(i=0;i<d.data.length;i+=4)d.data[i+1]=255-d.data[i+1];x.putImageData(d,64,36)
x.fillStyle='#000';x.fillRect(0,0,1,1);x.fillRect(127,0,1,1)
