import { PNG } from 'pngjs'; import fs from 'fs';
const [a,b,c] = process.argv.slice(2).map(f => PNG.sync.read(fs.readFileSync(f)));
const W=a.width,H=a.height; const bins={};
for (let y=0;y<H;y++) for (let x=0;x<W;x++){const i=(y*W+x)*4; const d=Math.max(...[0,1,2,3].map(k=>Math.abs(a.data[i+k]-b.data[i+k]))); if(d>20){const key=`${(x/50|0)*50},${(y/50|0)*50}`; bins[key]=(bins[key]||0)+1;}}
const top=Object.entries(bins).sort((p,q)=>q[1]-p[1]).slice(0,12); console.log(W,H,top);
const [x,y]=top[0][0].split(',').map(Number);
for (let yy=y;yy<y+50;yy+=7){let s='';for(let xx=x;xx<x+50;xx+=5){const i=(yy*W+xx)*4;s+=`${a.data[i+3]}/${b.data[i+3]}/${c.data[i+3]} `;}console.log(s);}
