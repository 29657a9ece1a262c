// Repeated low-alpha fills of the same pixels: how 8-bit blending rounds decides where the
// colour settles. Skia's source-over gives 25 for alpha after two 13/255 layers (13+13*242/255=25.3).
// frames: 0,1,30,120
// (expects are straight RGBA: premultiplied 0,10,5,13 reads back as 0,196,98,13)
// expect: 0 50 50 0 196 98 13
// expect: 1 50 350 199 49 9 130
x.fillStyle=R(0,200,100,.05);x.fillRect(0,0,100,100);x.fillStyle=R(200,50,10,.3);x.fillRect(frame*2,200,2,2);x.fillRect(0,300,100,100)
